// The VEPRO disassembler: an object::Program back to source text that reassembles to the identical .vbin.
#pragma once

#include "object/program.h"

#include <string>

namespace vepro::assembler {

// Declarations, EQU/DEF symbols, data, ORG/ENTRY, blocks, labels, instructions and LOC lines.
std::string disassemble(const object::Program& program);

}  // namespace vepro::assembler
