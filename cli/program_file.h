// Loading the .vbin named on the command line, shared by the subcommands that run or show a program.
#pragma once

#include <iostream>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>

#include "file_error.h"

#include "assembler/assembler.h"
#include "debugger/symbols.h"
#include "object/vbin.h"
#include "peripherals/mmu.h"

namespace vepro::cli {

// The checked program in `path`, or nothing after printing `vepro <command>: error: <path>: <why>`.
inline std::optional<object::Program> load_program(const char* command, const std::string& path) {
  std::string why = unreadable_reason(path);
  const std::optional<std::string> bytes = why.empty() ? assembler::read_whole_file(path) : std::nullopt;
  if (!bytes) {
    if (why.empty()) why = errno_text();
    std::cerr << "vepro " << command << ": error: " << path << ": cannot read the object file: " << why << '\n';
    return std::nullopt;
  }
  auto program = object::read(std::as_bytes(std::span(bytes->data(), bytes->size())));
  if (!program) {
    std::cerr << "vepro " << command << ": error: " << path << ": " << program.error().message() << '\n';
    return std::nullopt;
  }
  return std::move(*program);
}

// --safe-z: a register number, R(i) or a DEF name of the program, R(1)..R(1022) (R(0) is the scratch, R(1023)
// the status register). A bad one is a bad command line, whatever is wrong with it.
inline unsigned safe_z_register(const std::string& spec, const object::Program& program) {
  unsigned r = 0;
  try {
    r = debugger::Symbols(program, {}).register_index(spec);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--safe-z: ") + e.what());
  }
  if (r < 1 || r >= static_cast<unsigned>(periph::kStatusRegister))
    throw std::invalid_argument("--safe-z " + spec + ": R(" + std::to_string(r) + ") is outside R(1)..R(1022)");
  return r;
}

}  // namespace vepro::cli
