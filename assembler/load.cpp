// Pass 1: parses every line, follows INCLUDEs and collects what each statement defines.
#include "assembler/passes.h"

namespace vepro::assembler::pass {

void Assembler::truncate(const Arenas& a) {
  syntax_.nodes.resize(a.nodes);
  syntax_.operands.resize(a.operands);
  syntax_.steps.resize(a.steps);
}

void Assembler::load(std::string_view source, std::string owned, const std::string& name, int depth) {
  const uint32_t file = static_cast<uint32_t>(files_.size());
  files_.push_back({name, std::move(owned), {}});
  files_.back().text = files_.back().owned.empty() ? source : std::string_view(files_.back().owned);
  include_stack_.push_back(file);
  std::string_view rest = files_.back().text;
  uint32_t line = 0;
  while (!rest.empty()) {
    size_t newline = rest.find('\n');
    std::string_view text_line = rest.substr(0, newline);
    rest = newline == std::string_view::npos ? std::string_view() : rest.substr(newline + 1);
    if (!text_line.empty() && text_line.back() == '\r') text_line.remove_suffix(1);
    if (++line == 0 || text_line.size() > UINT32_MAX) {
      report_file_error(name, "more than 2^32 lines, or a line longer than 4 GiB: too large to assemble");
      break;
    }
    const uint32_t index = static_cast<uint32_t>(statements_.size());
    Statement& st = statements_.emplace_back();
    st.file = file;
    st.line = line;
    st.line_begin = text_line.data();
    st.line_length = static_cast<uint32_t>(text_line.size());
    detail::ParseError parse_error;
    const Arenas before = arenas();
    if (!detail::parse_line(text_line, st, syntax_, parse_error)) {
      error(index, parse_error.column, parse_error.message);
      continue;
    }
    collect(index, depth);
    // Instruction operands are parsed again when they are laid out: keeping every line's operands
    // would cost far more memory (and page faults) than parsing twice costs time.
    if (st.kind == StatementKind::instruction) truncate(before);
  }
  include_stack_.pop_back();
}

void Assembler::collect(uint32_t index, int depth) {
  const Statement& st = statements_[index];
  if (st.kind == StatementKind::directive) {
    switch (st.directive) {
      case Directive::DIM: case Directive::DIO: case Directive::FPL: case Directive::NCR: case Directive::SIL: case Directive::WOR:
      case Directive::SFZ: case Directive::SCZ: case Directive::SLK: case Directive::SRA:
      case Directive::SMT: case Directive::SHX: {
        uint32_t& first = declaration_[static_cast<size_t>(st.directive) - static_cast<size_t>(Directive::DIM)];
        if (first != kNone) error(index, st.mnemonic_column, std::string(st.mnemonic()) + " is declared twice (first at " + where(first) + ")");
        else first = index;
        break;
      }
      case Directive::LOC: loc_mode_ = true; break;
      case Directive::INCLUDE: include(index, depth); break;
      default: break;
    }
  }
  if (st.label().empty()) return;
  object::SymbolKind kind = object::SymbolKind::label;
  if (st.kind == StatementKind::directive && st.directive == Directive::EQU) kind = object::SymbolKind::equ;
  if (st.kind == StatementKind::directive && st.directive == Directive::DEF) kind = object::SymbolKind::def;
  if (st.kind == StatementKind::directive && kind == object::SymbolKind::label && st.directive != Directive::BGN) {
    error(index, st.label_column, "a label cannot name a " + std::string(st.mnemonic()) + " directive (only EQU, DEF, BGN and instructions)");
    return;
  }
  if (st.label().size() > kMaxNameLength) {
    error(index, st.label_column, "a name is at most 255 characters");
    return;
  }
  if (detail::is_reserved(st.label())) {
    error(index, st.label_column, "'" + std::string(st.label()) + "' is a reserved word (mnemonic, directive, flag, binary literal or kernel prefix) and cannot be a name");
    return;
  }
  auto [it, inserted] = symbol_index_.try_emplace(st.label(), static_cast<uint32_t>(symbols_.size()));
  if (!inserted) {
    error(index, st.label_column, "'" + std::string(st.label()) + "' is already defined at " + where(symbols_[it->second].statement));
    return;
  }
  Symbol& s = symbols_.emplace_back(Symbol{st.label(), kind, index});
  s.block_label = st.kind == StatementKind::directive && st.directive == Directive::BGN;
}

std::optional<std::pair<std::string, std::string>> Assembler::find_file(uint32_t statement, std::string_view name, uint32_t column) {
  std::vector<std::string> candidates;
  if (!name.empty() && name[0] == '/') {
    candidates.emplace_back(name);
  } else {
    candidates.push_back(directory_of(files_[statements_[statement].file].name) + std::string(name));
    for (const std::string& dir : options_.include_dirs) candidates.push_back(dir + (dir.empty() || dir.back() == '/' ? "" : "/") + std::string(name));
  }
  for (const std::string& path : candidates)
    if (auto text = options_.read_file(path)) return std::pair{path, std::move(*text)};
  std::string tried;
  for (const std::string& path : candidates) tried += (tried.empty() ? "" : ", ") + path;
  error(statement, column, "cannot read '" + std::string(name) + "' (tried " + tried + ")");
  return std::nullopt;
}

std::optional<std::string_view> Assembler::string_argument(uint32_t statement, size_t k, const char* what) {
  const Statement& st = statements_[statement];
  auto ops = syntax_.operands_of(st);
  if (k >= ops.size() || ops[k].kind != OperandKind::string) {
    error(statement, k < ops.size() ? ops[k].column : st.mnemonic_column, std::string(st.mnemonic()) + " needs " + what + " as a quoted string");
    return std::nullopt;
  }
  return ops[k].name;
}

void Assembler::include(uint32_t index, int depth) {
  const Statement& st = statements_[index];
  if (st.operand_count != 1) return error(index, st.mnemonic_column, "INCLUDE takes one quoted file name");
  auto name = string_argument(index, 0, "the file name");
  if (!name) return;
  if (depth >= kMaxIncludeDepth) return error(index, st.mnemonic_column, "INCLUDE nested deeper than 16 files");
  auto found = find_file(index, *name, syntax_.operands_of(st)[0].column);
  if (!found) return;
  for (uint32_t f : include_stack_)
    if (files_[f].name == found->first) return error(index, st.mnemonic_column, "INCLUDE cycle: '" + found->first + "' is already being assembled");
  load({}, std::move(found->second), found->first, depth + 1);
}

}  // namespace vepro::assembler::pass
