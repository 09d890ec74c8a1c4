// Shared helpers of the VM tests: assemble VEPRO text and run it on a machine that keeps its final state.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "assembler/assembler.h"
#include "peripherals/setpoint.h"
#include "vm/machine.h"

namespace vepro::vm::testing {

inline object::Program assemble_or_fail(const std::string& source, const std::string& name = "test.vasm") {
  assembler::Result r = assembler::assemble(source, name);
  std::string errors;
  for (const auto& d : r.diagnostics)
    if (d.severity == assembler::Diagnostic::Severity::error) errors += assembler::format(d) + "\n";
  if (!r.ok()) {
    ADD_FAILURE() << "assembly failed:\n" << errors;
    return {};
  }
  return *r.program;
}

// A finished run: the machine (for its final registers), its stream and result.
struct VmRun {
  std::unique_ptr<periph::MemorySink> sink;
  std::unique_ptr<Machine> machine;
  RunResult result;
  const periph::SetpointBlock& stream() const { return sink->stream; }
  const periph::RegisterFile& registers(int kernel = 0) const { return machine->kernel(kernel).registers(); }
  std::string fault_text() const { return result.fault ? result.fault->message() : std::string("(no fault)"); }
};

inline VmRun run_program(const object::Program& program, MachineOptions options = {}) {
  VmRun r;
  r.sink = std::make_unique<periph::MemorySink>(static_cast<int>(program.config.dim));
  r.machine = std::make_unique<Machine>(program, *r.sink, options);
  r.result = r.machine->run();
  return r;
}

inline VmRun run_source(const std::string& source, MachineOptions options = {}) {
  return run_program(assemble_or_fail(source), options);
}

}  // namespace vepro::vm::testing
