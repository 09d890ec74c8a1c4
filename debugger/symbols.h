// The program's names for the debugger: symbols by name, the nearest label of an address, file:line, source text.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "object/program.h"

namespace vepro::debugger {

// A code or data address as every debugger view writes it: 0x0000210c.
std::string hex_address(uint32_t address);

class Symbols {
 public:
  // `source_dirs` are searched for the source files named in the line table (after the name as stored).
  Symbols(const object::Program& program, std::vector<std::string> source_dirs);

  const object::Symbol* find(const std::string& name) const;
  // " (did you mean 'Loop'?)" for the closest name, or "" when nothing is close.
  std::string suggestion(const std::string& name) const;
  // "Loop+8" for a code address: the nearest label (or "BGN 2" kernel block) at or below it; "" when none.
  std::string label_of(uint32_t address) const;
  // The line table's entry for an instruction address, if any.
  const object::LineEntry* line_of(uint32_t address) const;
  // "table5-5.vasm:48", or "".
  std::string where(uint32_t address) const;
  // The text of a source line, when the file can be found; nothing otherwise.
  std::optional<std::string> source_text(const object::LineEntry& entry) const;
  // The code address of a source position: the first instruction on `line` of the file whose name is `file` or
  // ends with "/file", or on the next line that has code. Throws std::invalid_argument naming what is missing.
  uint32_t address_of_line(const std::string& file, uint32_t line) const;
  // A register given as a DEF name, "R(6)" or "6"; throws std::invalid_argument for anything else.
  unsigned register_index(const std::string& spec) const;
  // The DEF name of R(index) ("Y"), or "" when it has none.
  const std::string& register_name(int index) const;
  const object::Program& program() const { return program_; }

 private:
  const object::Program& program_;
  std::vector<std::string> source_dirs_;
  std::vector<const object::Symbol*> labels_;  // by address
  std::map<uint32_t, std::string> register_names_;
  mutable std::map<uint32_t, std::optional<std::vector<std::string>>> sources_;  // by file index, read once
};

}  // namespace vepro::debugger
