// Symbol, label and source-line look-ups over a Program's symbol and line tables.
#include "debugger/symbols.h"

#include <cstdio>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace vepro::debugger {

std::string hex_address(uint32_t address) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%08x", address);
  return text;
}

namespace {

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::optional<std::vector<std::string>> read_lines(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(std::move(line));
  }
  return lines;
}

}  // namespace

Symbols::Symbols(const object::Program& program, std::vector<std::string> source_dirs)
    : program_(program), source_dirs_(std::move(source_dirs)) {
  for (const object::Symbol& s : program_.symbols)
    if (s.kind == object::SymbolKind::label) labels_.push_back(&s);
    else if (s.kind == object::SymbolKind::def) register_names_.try_emplace(s.value, s.name);  // the first by name
  std::stable_sort(labels_.begin(), labels_.end(), [](auto* a, auto* b) { return a->value < b->value; });
}

const object::Symbol* Symbols::find(const std::string& name) const {
  auto it = std::lower_bound(program_.symbols.begin(), program_.symbols.end(), name,
                             [](const object::Symbol& s, const std::string& n) { return s.name < n; });
  return it != program_.symbols.end() && it->name == name ? &*it : nullptr;
}

unsigned Symbols::register_index(const std::string& spec) const {
  if (const object::Symbol* s = find(spec); s && s->kind == object::SymbolKind::def) return s->value;
  std::string digits = spec.starts_with("R(") && spec.ends_with(")") ? spec.substr(2, spec.size() - 3) : spec;
  if (digits.empty() || digits.size() > 4 || digits.find_first_not_of("0123456789") != std::string::npos)
    throw std::invalid_argument("'" + spec + "' is neither a register number nor a DEF name of the program" + suggestion(spec));
  return static_cast<unsigned>(std::stoul(digits));
}

const std::string& Symbols::register_name(int index) const {
  static const std::string none;
  auto it = register_names_.find(static_cast<uint32_t>(index));
  return it == register_names_.end() ? none : it->second;
}

std::string Symbols::suggestion(const std::string& name) const {
  const object::Symbol* best = nullptr;
  size_t best_distance = std::max<size_t>(1, name.size() / 3) + 1;  // a typo or two, not another word
  for (const object::Symbol& s : program_.symbols) {
    size_t d = edit_distance(name, s.name);
    if (d < best_distance) best = &s, best_distance = d;
  }
  return best ? " (did you mean '" + best->name + "'?)" : "";
}

std::string Symbols::label_of(uint32_t address) const {
  // The nearest label or kernel block start at or below the address; a label wins a tie.
  std::string name;
  uint32_t base = 0;
  auto it = std::upper_bound(labels_.begin(), labels_.end(), address,
                             [](uint32_t a, const object::Symbol* s) { return a < s->value; });
  if (it != labels_.begin()) name = (*std::prev(it))->name, base = (*std::prev(it))->value;
  for (const object::Block& b : program_.blocks)
    if (b.address <= address && (name.empty() || b.address > base))
      name = "BGN " + std::to_string(b.kernel), base = b.address;
  if (name.empty()) return "";
  return address == base ? name : name + "+" + std::to_string(address - base);
}

const object::LineEntry* Symbols::line_of(uint32_t address) const {
  auto it = std::lower_bound(program_.lines.begin(), program_.lines.end(), address,
                             [](const object::LineEntry& e, uint32_t a) { return e.address < a; });
  return it != program_.lines.end() && it->address == address && it->file < program_.files.size() ? &*it : nullptr;
}

std::string Symbols::where(uint32_t address) const {
  const object::LineEntry* e = line_of(address);
  return e ? program_.files[e->file] + ":" + std::to_string(e->line) : "";
}

std::optional<std::string> Symbols::source_text(const object::LineEntry& entry) const {
  auto [it, fresh] = sources_.try_emplace(entry.file);
  if (fresh) {
    std::filesystem::path stored = program_.files[entry.file];
    it->second = read_lines(stored);
    for (const std::string& dir : source_dirs_) {
      if (it->second) break;
      it->second = read_lines(std::filesystem::path(dir) / stored);
      if (!it->second) it->second = read_lines(std::filesystem::path(dir) / stored.filename());
    }
  }
  if (!it->second || entry.line == 0 || entry.line > it->second->size()) return std::nullopt;
  return (*it->second)[entry.line - 1];
}

uint32_t Symbols::address_of_line(const std::string& file, uint32_t line) const {
  std::optional<uint32_t> index;
  for (uint32_t i = 0; i < program_.files.size() && !index; ++i) {
    const std::string& f = program_.files[i];
    if (f == file || (f.size() > file.size() && f.ends_with(file) && f[f.size() - file.size() - 1] == '/')) index = i;
  }
  if (!index) throw std::invalid_argument("no source file '" + file + "' in the line table");
  const object::LineEntry* best = nullptr;
  for (const object::LineEntry& e : program_.lines)
    if (e.file == *index && e.line >= line && (!best || e.line < best->line || (e.line == best->line && e.address < best->address)))
      best = &e;
  if (!best) throw std::invalid_argument("no code at or after line " + std::to_string(line) + " of " + file);
  return best->address;
}

}  // namespace vepro::debugger
