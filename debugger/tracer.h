// The commit log of `trace on FILE` and `vepro run --trace`: one line per executed instruction with what it changed.
#pragma once

#include <cstdint>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <vector>

#include "debugger/symbols.h"
#include "peripherals/setpoint.h"
#include "vm/machine.h"

namespace vepro::debugger {

// FNV-1a over a curve's axes, values and pieces: equal curves, equal prints; any change shows (with
// overwhelming probability) as a different print.
uint64_t curve_fingerprint(const periph::Curve& curve);

// "C(2)=x,z 1000 points 1 piece" style summary of a curve register.
std::string curve_summary(const periph::Curve& curve);

// Call before() just ahead of an instruction of kernel k and line() right after it; the line names every
// register, flag, curve and PLC change, the setpoints it output and call-stack or round changes, e.g.
//   "17 k2 0x00002220 table5-5.vasm:77 ADD Y,DeltaY*2 ; Y=2000 R(0)=2000".
class Tracer {
 public:
  explicit Tracer(const Symbols& symbols) : symbols_(symbols) {}
  void before(vm::Machine& machine, int kernel, size_t pc, size_t output_rows);
  // `last_point` is the newest setpoint's axes (when output_rows grew).
  std::string line(vm::Machine& machine, uint64_t index, size_t output_rows, std::span<const int32_t> last_point) const;

 private:
  struct Snapshot {
    int kernel = 0;
    size_t pc = 0;
    std::vector<int32_t> r;
    std::vector<uint64_t> curves;  // fingerprints
    uint32_t plc = 0;
    size_t output_rows = 0;
    size_t depth = 0;
  };
  static Snapshot take(vm::Machine& machine, int kernel, size_t pc, size_t output_rows);
  const Symbols& symbols_;
  Snapshot before_;
};

// Runs a program to its end on the debugger's schedule, writing the trace of every instruction (vepro run --trace).
vm::RunResult run_traced(object::Program program, periph::SetpointSink& sink, vm::MachineOptions options,
                         std::ostream& trace);

}  // namespace vepro::debugger
