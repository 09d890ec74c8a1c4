// The program image the VM runs: machine configuration, code, memory image, kernel blocks, symbols, line table.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace vepro::object {

// The declarations DIM DIO FPL NCR SIL WOR SFZ SCZ SLK SRA SMT SHX, with the values a program gets when it does not declare them.
struct Config {
  uint32_t dim = 3;     // axes, 1..15
  uint32_t dio = 0;     // digital I/O channels, 0..64
  uint32_t fpl = 0;     // fixed-point fraction bits of MUL, 0..31
  uint32_t ncr = 1024;  // curve registers C(0)..C(ncr-1), 1..1024
  uint32_t sil = 1;     // largest linear-interpolation step in counts, >= 1
  uint32_t wor = 4;     // word length in bytes; 4 only
  uint32_t sfz = 0;     // R(sfz) holds the absolute Z rapid moves rise to, 1..1022; 0: none (straight rapids)
  uint32_t scz = 0;     // R(scz) holds the clearance plane (safe motion, docs/reference/isa.md); 0: none
  uint32_t slk = 0;     // R(slk) holds the longest link made at depth (counts); 0: none (always retract)
  uint32_t sra = 0;     // R(sra) holds the entry ramp, descent per 1000 counts of travel; 0: none (plunge)
  uint32_t smt = 0;     // R(smt) holds the Z of the material top at the next entry; 0: none (entries start at the plane)
  uint32_t shx = 0;     // R(shx) holds the radius of helix entries (counts); 0: none (a piece no ramp fits is plunged)
  bool operator==(const Config&) const = default;
};

// Consecutive memory words starting at a byte address (a multiple of 4).
struct Segment {
  uint32_t address = 0;
  std::vector<uint32_t> words;
  bool operator==(const Segment&) const = default;
};

// Where kernel k's code block (BGN k .. END k) starts.
struct Block {
  uint32_t kernel = 0;  // 1..15
  uint32_t address = 0;
  bool operator==(const Block&) const = default;
};

enum class SymbolKind : uint32_t { label = 0, equ = 1, def = 2 };

// label: a code address; equ: a memory address (or constant); def: a register index.
struct Symbol {
  std::string name;
  SymbolKind kind = SymbolKind::label;
  uint32_t value = 0;
  bool operator==(const Symbol&) const = default;
};

// The source position of the instruction at a code address; `file` indexes Program::files.
struct LineEntry {
  uint32_t address = 0;
  uint32_t file = 0;
  uint32_t line = 0;    // 1-based
  uint32_t column = 0;  // 1-based
  bool operator==(const LineEntry&) const = default;
};

// Invariants (checked by object::read): code is non-empty and decodes instruction by instruction from
// code_origin; entry, block and label addresses are instruction boundaries (labels may also be the end);
// memory segments are sorted, non-empty, neither overlap nor touch each other, and do not overlap the code; blocks are
// sorted by kernel, symbols by name, line entries by address.
struct Program {
  Config config;
  uint32_t code_origin = 0;  // byte address of code[0]
  uint32_t entry = 0;        // where the master kernel (0) starts
  std::vector<uint32_t> code;
  std::vector<Segment> memory;
  std::vector<Block> blocks;
  std::vector<Symbol> symbols;
  std::vector<std::string> files;
  std::vector<LineEntry> lines;

  uint64_t code_end() const { return code_origin + 4ull * code.size(); }
  bool operator==(const Program&) const = default;
};

}  // namespace vepro::object
