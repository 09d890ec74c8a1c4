// A VM fault as a value: what went wrong, in which kernel, at which instruction and source line.
#pragma once

#include <cstdint>
#include <string>

#include "peripherals/fault.h"

namespace vepro::vm {

using periph::FaultKind;

struct Fault {
  FaultKind kind = FaultKind::kOpcode;
  int kernel = 0;
  uint32_t pc = 0;           // code address of the instruction
  std::string instruction;   // its listing text
  std::string source;        // "file:line", empty when the line table has no entry
  std::string what;          // the reason

  // "kernel 0 at 0x2018 (prog.vasm:12) `MOV R(4),@0x10`: memory: memory address 16 holds no data ..."
  std::string message() const;
};

}  // namespace vepro::vm
