// Disassembler: prints a Program as source that `vepro asm` turns back into the identical .vbin.
#include "assembler/disassembler.h"

#include "isa/isa.h"

#include <cstdio>
#include <map>

namespace vepro::assembler {
namespace {

constexpr const char* kIndent = "        ";
constexpr size_t kDataPerLine = 8;

std::string hex(uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%X", v);
  return buf;
}

}  // namespace

std::string disassemble(const object::Program& p) {
  using object::SymbolKind;
  std::string out = "; disassembled by vepro disasm; reassembles to the identical .vbin\n";
  const object::Config& c = p.config;
  const std::pair<const char*, uint32_t> declarations[] = {{"DIM", c.dim}, {"DIO", c.dio}, {"FPL", c.fpl}, {"NCR", c.ncr}, {"SIL", c.sil}, {"WOR", c.wor}};
  for (auto [name, value] : declarations) out += std::string(kIndent) + name + " " + std::to_string(value) + "\n";
  for (auto [reg, name] : {std::pair{c.sfz, "SFZ"}, std::pair{c.scz, "SCZ"}, std::pair{c.slk, "SLK"}, std::pair{c.sra, "SRA"},
                          std::pair{c.smt, "SMT"}, std::pair{c.shx, "SHX"}})
    if (reg != 0) out += std::string(kIndent) + name + " R(" + std::to_string(reg) + ")\n";

  // Symbols are sorted by name, so the first name for a value is the one printed.
  std::map<uint32_t, std::string_view> register_names, memory_names;
  std::multimap<uint32_t, std::string_view> labels;
  for (const object::Symbol& s : p.symbols) {
    if (s.kind == SymbolKind::def) {
      register_names.emplace(s.value, s.name);
      out += s.name + " DEF R(" + std::to_string(s.value) + ")\n";
    } else if (s.kind == SymbolKind::equ) {
      memory_names.emplace(s.value, s.name);
      out += s.name + " EQU " + hex(s.value) + "\n";
    } else {
      labels.emplace(s.value, s.name);
    }
  }
  for (const object::Segment& seg : p.memory) {
    for (size_t k = 0; k < seg.words.size(); k += kDataPerLine) {
      out += std::string(kIndent) + "DATA " + hex(seg.address + 4 * static_cast<uint32_t>(k));
      for (size_t w = k; w < seg.words.size() && w < k + kDataPerLine; ++w) out += ", " + std::to_string(static_cast<int32_t>(seg.words[w]));
      out += '\n';
    }
  }

  const isa::SymbolLookup names = [&](isa::Mode mode, uint32_t word) -> std::optional<std::string_view> {
    const std::map<uint32_t, std::string_view>* table = mode == isa::Mode::reg ? &register_names : mode == isa::Mode::memory ? &memory_names : nullptr;
    if (table) {
      auto it = table->find(word);
      if (it != table->end()) return it->second;
    } else if (mode == isa::Mode::code) {
      auto it = labels.find(word);
      if (it != labels.end()) return it->second;
    }
    return std::nullopt;
  };

  out += std::string(kIndent) + "ORG " + hex(p.code_origin) + "\n";
  if (p.entry != p.code_origin) out += std::string(kIndent) + "ENTRY " + std::string(names(isa::Mode::code, p.entry).value_or(hex(p.entry))) + "\n";

  auto print_labels = [&](uint32_t address) {
    auto [first, last] = labels.equal_range(address);
    for (auto it = first; it != last; ++it) out += std::string(it->second) + ":\n";
  };
  size_t next_line = 0;
  bool location_known = false;  // the LOC state the assembler will be in; unset until the first LOC
  const object::LineEntry* current = nullptr;
  for (size_t pc = 0; pc < p.code.size();) {
    const uint32_t address = p.code_origin + 4 * static_cast<uint32_t>(pc);
    print_labels(address);
    for (const object::Block& b : p.blocks)
      if (b.address == address) out += std::string(kIndent) + "BGN " + std::to_string(b.kernel) + "\n";
    while (next_line < p.lines.size() && p.lines[next_line].address < address) ++next_line;
    const object::LineEntry* line = next_line < p.lines.size() && p.lines[next_line].address == address ? &p.lines[next_line] : nullptr;
    const bool same = location_known && ((!line && !current) || (line && current && line->file == current->file && line->line == current->line && line->column == current->column));
    if (!same) {
      out += std::string(kIndent) + "LOC";
      if (line) out += " \"" + p.files[line->file] + "\", " + std::to_string(line->line) + ", " + std::to_string(line->column);
      out += '\n';
      location_known = true;
      current = line;
    }
    auto in = isa::decode(p.code, pc);
    if (!in) {  // object::read never yields such a program; say so rather than print garbage
      out += "; cannot decode the word at " + hex(address) + ": " + in.error().reason + "\n";
      break;
    }
    out += std::string(kIndent) + isa::format(*in, names) + "\n";
    pc += in->size();
  }
  print_labels(static_cast<uint32_t>(p.code_end()));
  return out;
}

}  // namespace vepro::assembler
