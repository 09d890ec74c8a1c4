// What the dump commands print: locations, kernels, registers, curves, memory, the listing and the DCU output.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "debugger/session.h"

namespace vepro::debugger {

// "kernel 0 at 0x000020f8 <Loop> table5-5.vasm:48: STA 15" and, when the source file is found, its line.
std::string location_text(Session& session, int kernel);

std::string kernels_text(Session& session);
nlohmann::json kernels_json(Session& session);

// R registers (DEF names, changed since the previous stop marked '*'), S by flag, P decoded, curve registers.
// Without `all` only R(0)..R(DIM), named, non-zero and changed registers are listed.
std::string regs_text(Session& session, int kernel, bool all);
nlohmann::json regs_json(Session& session, int kernel, bool all = false);

// Axes, length, pieces, first and last points, bounding box; `plot` adds a character plot of the first two axes.
std::string curve_text(Session& session, int kernel, const CurveName& name, bool plot);
nlohmann::json curve_json(Session& session, int kernel, const CurveName& name);

// `count` words from a byte address, hex and decimal; throws periph::FaultError where there is no data.
std::string mem_text(Session& session, uint32_t address, uint32_t count);
nlohmann::json mem_json(Session& session, uint32_t address, uint32_t count);

// `before` instructions ahead of the kernel's next one and `after` from it, with source lines.
std::string disasm_text(Session& session, int kernel, size_t before, size_t after);

// The last `count` setpoints sent to the DCU's sink.
std::string out_text(Session& session, size_t count);
nlohmann::json out_json(Session& session, size_t count);
// The same document as out_json(...).dump(2) followed by a newline, written row by row (bounded memory).
void write_out_json(Session& session, size_t count, std::ostream& out);

}  // namespace vepro::debugger
