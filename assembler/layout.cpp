// Pass 2, directives: lays out the code and data (ORG, BLOCK, ENTRY, DATA, DATAFILE, DY10FILE, LOC, the declarations).
#include "assembler/passes.h"

#include "object/config.h"

namespace vepro::assembler::pass {

uint32_t Assembler::config_value(size_t k, uint32_t fallback, int64_t lo, int64_t hi, const char* why) {
  const uint32_t statement = declaration_[k];
  if (statement == kNone) return fallback;
  const Statement& st = statements_[statement];
  auto ops = syntax_.operands_of(st);
  if (ops.size() != 1 || ops[0].kind == OperandKind::string) {
    error(statement, st.mnemonic_column, std::string(st.mnemonic()) + " takes one number");
    return fallback;
  }
  auto v = evaluate(ops[0].expr, statement, Context::value);
  if (!v) return fallback;
  if (*v < lo || *v > hi) {
    error(statement, ops[0].column, std::string(st.mnemonic()) + " " + std::to_string(*v) + " is outside " + std::to_string(lo) + ".." +
                                        (hi == UINT32_MAX ? std::string("2^32-1") : std::to_string(hi)) + why);
    return fallback;
  }
  return static_cast<uint32_t>(*v);
}

uint32_t Assembler::declared_register(Directive d, const char* example) {
  const std::string name(isa::kDirectives[static_cast<size_t>(d)].name);
  const uint32_t statement = declaration_[static_cast<size_t>(d) - static_cast<size_t>(Directive::DIM)];
  if (statement == kNone) return 0;
  const Statement& st = statements_[statement];
  auto refuse = [&](uint32_t column, const std::string& why) {
    error(statement, column, why);
    return 0u;
  };
  const std::string usage = name + " takes one register, as in " + name + " R(6) or " + name + " " + example + " (a DEF name)";
  auto ops = syntax_.operands_of(st);
  if (ops.size() != 1) return refuse(st.mnemonic_column, usage);
  const OperandSyntax& op = ops[0];
  std::optional<int64_t> r;
  if (op.kind == OperandKind::reg) {
    r = evaluate(op.expr, statement, Context::value);
  } else if (op.kind == OperandKind::value && op.expr.size == 1 && syntax_.nodes[op.expr.first].op == ExprOp::name) {
    std::string_view name = syntax_.nodes[op.expr.first].name;
    auto it = symbol_index_.find(name);
    if (it == symbol_index_.end()) return refuse(op.column, "undefined name '" + std::string(name) + "'");
    Symbol& s = symbols_[it->second];
    s.used = true;
    if (s.kind != object::SymbolKind::def) return refuse(op.column, "'" + std::string(name) + "' is not a DEF name; " + usage);
    r = symbol_value(it->second);
  } else {
    return refuse(op.column, usage);
  }
  if (!r) return 0;
  if (*r < 1 || *r >= isa::kStatusRegister)
    return refuse(op.column, name + " register R(" + std::to_string(*r) + ") is outside R(1)..R(1022) (R(0) is the scratch register, R(1023) the status)");
  return static_cast<uint32_t>(*r);
}

void Assembler::lay_out() {
  object::Config& c = program_.config;
  c.dim = config_value(0, c.dim, 1, isa::kMaxAxis, "");
  c.dio = config_value(1, c.dio, 0, 64, "");
  c.fpl = config_value(2, c.fpl, 0, 31, " (fraction bits of a 32-bit word)");
  c.ncr = config_value(3, c.ncr, 1, isa::kCurveCount, "");
  c.sil = config_value(4, c.sil, 1, UINT32_MAX, "");
  c.wor = config_value(5, c.wor, 4, 4, ": only 4-byte words are supported, the encoding and the VM use 32-bit words");
  c.sfz = declared_register(Directive::SFZ, "Zup");
  c.scz = declared_register(Directive::SCZ, "Zclear");
  c.slk = declared_register(Directive::SLK, "MaxLink");
  c.sra = declared_register(Directive::SRA, "Ramp");
  c.smt = declared_register(Directive::SMT, "MaterialTop");
  c.shx = declared_register(Directive::SHX, "Helix");
  // What the VM would refuse of the declarations together (object/config.h), at the declaration it names; each
  // value's own range was checked above with its column.
  for (const object::ConfigProblem& problem : object::config_problems(c))
    if (const uint32_t at = declaration_[static_cast<size_t>(problem.at)]; at != kNone)
      error(at, statements_[at].mnemonic_column, problem.message);
  if (options_.listing) placed_.resize(statements_.size());
  for (uint32_t k = 0; k < statements_.size(); ++k) {
    if (options_.listing) placed_[k].code_begin = static_cast<uint32_t>(program_.code.size());
    place(k);
    if (options_.listing) placed_[k].code_end = static_cast<uint32_t>(program_.code.size());
  }
  finish();
}

void Assembler::place(uint32_t index) {
  const Statement& st = statements_[index];
  if (!st.label().empty()) {
    auto it = symbol_index_.find(st.label());
    if (it != symbol_index_.end() && symbols_[it->second].statement == index) {
      if (symbols_[it->second].kind == object::SymbolKind::label) pending_labels_.push_back(it->second);
      else symbol_value(it->second);
    }
  }
  if (st.kind == StatementKind::directive) return directive(index);
  if (st.kind != StatementKind::instruction) return;
  const Arenas before = arenas();
  Statement again;
  detail::ParseError unused;
  detail::parse_line(st.text(), again, syntax_, unused);  // it parsed in pass 1, so it parses now
  statements_[index].first_operand = again.first_operand;
  statements_[index].operand_count = again.operand_count;
  assemble_instruction(index);
  truncate(before);
}

void Assembler::directive(uint32_t index) {
  const Statement& st = statements_[index];
  switch (st.directive) {
    case Directive::EQU:
    case Directive::DEF:
      if (st.label().empty()) error(index, st.mnemonic_column, std::string(st.mnemonic()) + " needs a name before it, as in " + (st.directive == Directive::EQU ? "Rtab EQU 0x10" : "X DEF R(1)"));
      return;
    case Directive::BGN: return begin_block(index);
    case Directive::ORG: return org(index);
    case Directive::ENTRY: return entry(index);
    case Directive::DATA: return data(index);
    case Directive::DATAFILE: return data_file(index);
    case Directive::DY10FILE: return dy10_file(index);
    case Directive::LOC: return loc(index);
    default: return;  // INCLUDE is done while loading, the declarations before the layout
  }
}

std::optional<int64_t> Assembler::single_value(uint32_t index, const char* example) {
  const Statement& st = statements_[index];
  auto ops = syntax_.operands_of(st);
  if (ops.size() != 1 || ops[0].kind == OperandKind::string) {
    error(index, st.mnemonic_column, std::string(st.mnemonic()) + " takes one expression, as in " + example);
    return std::nullopt;
  }
  return evaluate(ops[0].expr, index, Context::value);
}

void Assembler::begin_block(uint32_t index) {
  auto k = single_value(index, "BGN 1");
  if (!k) return;
  const uint32_t column = syntax_.operands_of(statements_[index])[0].column;
  if (*k < 1 || *k > isa::kMaxKernel) return error(index, column, "kernel " + std::to_string(*k) + " is outside 1..15 (kernel 0 is the master)");
  const uint32_t kernel = static_cast<uint32_t>(*k);
  for (const auto& [other, statement] : pending_blocks_)
    if (other == kernel) return error(index, column, "block " + std::to_string(kernel) + " is already begun at " + where(statement));
  for (const object::Block& b : program_.blocks)
    if (b.kernel == kernel) return error(index, column, "block " + std::to_string(kernel) + " is already begun earlier");
  if (open_block_) warning(index, statements_[index].mnemonic_column, "BGN " + std::to_string(kernel) + " while block " + std::to_string(open_block_) + " (begun at " + where(open_block_statement_) + ") has no END " + std::to_string(open_block_));
  open_block_ = kernel;
  open_block_statement_ = index;
  flow_ended_at_ = kNone;
  pending_blocks_.push_back({kernel, index});
}

void Assembler::org(uint32_t index) {
  const Statement& st = statements_[index];
  if (org_statement_ != kNone) return error(index, st.mnemonic_column, "ORG is given twice (first at " + where(org_statement_) + "): the code is one contiguous section");
  if (!program_.code.empty()) return error(index, st.mnemonic_column, "ORG after instructions: it must come before the first instruction");
  org_statement_ = index;
  auto v = single_value(index, "ORG 0x2018");
  if (!v) return;
  const uint32_t column = syntax_.operands_of(st)[0].column;
  if (*v < 0 || *v > UINT32_MAX || *v % 4) return error(index, column, "ORG " + std::to_string(*v) + " is not a word-aligned 32-bit address");
  program_.code_origin = static_cast<uint32_t>(*v);
}

void Assembler::entry(uint32_t index) {
  const Statement& st = statements_[index];
  if (entry_statement_ != kNone) return error(index, st.mnemonic_column, "ENTRY is given twice (first at " + where(entry_statement_) + ")");
  entry_statement_ = index;
  auto ops = syntax_.operands_of(st);
  if (ops.size() == 1 && ops[0].expr.size == 1 && syntax_.nodes[ops[0].expr.first].op == ExprOp::name) {
    auto it = symbol_index_.find(syntax_.nodes[ops[0].expr.first].name);
    if (it != symbol_index_.end() && symbols_[it->second].kind == object::SymbolKind::label) {
      symbols_[it->second].used = true;
      fixups_.push_back({kEntryFixup, it->second});
      return;
    }
  }
  auto v = single_value(index, "ENTRY Main");
  if (!v) return;
  if (*v < 0 || *v > UINT32_MAX) return error(index, ops[0].column, "ENTRY address " + std::to_string(*v) + " is outside 32 bits");
  program_.entry = static_cast<uint32_t>(*v);
}

std::optional<uint32_t> Assembler::data_address(uint32_t index, const OperandSyntax& op) {
  if (op.kind == OperandKind::string) {
    error(index, op.column, "expected a memory address, found a string");
    return std::nullopt;
  }
  auto v = evaluate(op.expr, index, Context::value);
  if (!v) return std::nullopt;
  if (*v < 0 || *v > UINT32_MAX || *v % 4) {
    error(index, op.column, "data address " + std::to_string(*v) + " is not a word-aligned 32-bit address");
    return std::nullopt;
  }
  return static_cast<uint32_t>(*v);
}

void Assembler::add_data(uint32_t index, uint32_t address, std::vector<uint32_t> words) {
  const Statement& st = statements_[index];
  if (words.empty()) return error(index, st.mnemonic_column, std::string(st.mnemonic()) + " places no words");
  if (address + 4ull * words.size() > (1ull << 32)) return error(index, st.mnemonic_column, std::string(st.mnemonic()) + " runs past the 32-bit address space");
  if (options_.listing) placed_[index].data = static_cast<uint32_t>(data_.size());
  data_.push_back({address, std::move(words), index});
}

void Assembler::data(uint32_t index) {
  auto ops = syntax_.operands_of(statements_[index]);
  if (ops.size() < 2) return error(index, statements_[index].mnemonic_column, "DATA needs an address and at least one value, as in DATA X0, 10");
  auto at = data_address(index, ops[0]);
  std::vector<uint32_t> words;
  words.reserve(ops.size() - 1);
  bool ok = at.has_value();
  for (size_t k = 1; k < ops.size(); ++k) {
    if (ops[k].kind == OperandKind::string) {
      error(index, ops[k].column, "DATA values are numbers, not strings");
      ok = false;
      continue;
    }
    auto v = evaluate(ops[k].expr, index, Context::value);
    if (!v) ok = false;
    else words.push_back(word_of(*v, index, ops[k].column));
  }
  if (ok) add_data(index, *at, std::move(words));
}

bool Assembler::parse_integer(std::string_view text, int64_t& out) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r')) text.remove_suffix(1);
  bool negative = false;
  if (!text.empty() && (text[0] == '-' || text[0] == '+')) {
    negative = text[0] == '-';
    text.remove_prefix(1);
  }
  int base = 10;
  if (text.size() > 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X')) {
    base = 16;
    text.remove_prefix(2);
  }
  if (text.empty()) return false;
  int64_t v = 0;
  for (char c : text) {
    int d = c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : c >= 'A' && c <= 'F' ? c - 'A' + 10 : 99;
    if (d >= base || v > (INT64_MAX - d) / base) return false;
    v = v * base + d;
  }
  out = negative ? -v : v;
  return true;
}

std::optional<Assembler::FileOperands> Assembler::file_operands(uint32_t index, size_t count, const char* usage, const char* what) {
  auto ops = syntax_.operands_of(statements_[index]);
  if (ops.size() != count) {
    error(index, statements_[index].mnemonic_column, usage);
    return std::nullopt;
  }
  // Both are looked at, so that a statement wrong in both says so at once.
  FileOperands file;
  file.at = data_address(index, ops[0]);
  file.name = string_argument(index, 1, what);
  return file;
}

void Assembler::data_file(uint32_t index) {
  auto file = file_operands(index, 3, "DATAFILE takes an address, a quoted CSV file name and a column number, as in DATAFILE Bcur, \"curve.csv\", 0",
                            "the CSV file name");
  if (!file) return;
  auto ops = syntax_.operands_of(statements_[index]);
  if (ops[2].kind == OperandKind::string) return error(index, ops[2].column, "the column is a number (0 = first)");
  auto column = evaluate(ops[2].expr, index, Context::value);
  if (!file->at || !file->name || !column) return;
  if (*column < 0 || *column > 65535) return error(index, ops[2].column, "column " + std::to_string(*column) + " is outside 0..65535");
  auto found = find_file(index, *file->name, ops[1].column);
  if (!found) return;
  std::vector<uint32_t> words;
  std::string_view rest = found->second;
  uint32_t line = 0;
  bool first_row = true;
  while (!rest.empty()) {
    size_t newline = rest.find('\n');
    std::string_view row = rest.substr(0, newline);
    rest = newline == std::string_view::npos ? std::string_view() : rest.substr(newline + 1);
    ++line;
    if (row.find_first_not_of(" \t\r") == std::string_view::npos) continue;
    std::string_view field = row;
    for (int64_t k = 0; k < *column; ++k) {
      size_t comma = field.find(',');
      if (comma == std::string_view::npos) return error(index, ops[2].column, found->first + ":" + std::to_string(line) + ": the row has only " + std::to_string(k + 1) + " column(s), column " + std::to_string(*column) + " asked for");
      field = field.substr(comma + 1);
    }
    field = field.substr(0, field.find(','));
    int64_t v = 0;
    const bool is_number = parse_integer(field, v);
    if (!is_number && first_row) {
      first_row = false;
      continue;  // a header row
    }
    first_row = false;
    if (!is_number) return error(index, ops[1].column, found->first + ":" + std::to_string(line) + ": '" + std::string(field) + "' is not an integer");
    if (v < INT32_MIN || v > UINT32_MAX) return error(index, ops[1].column, found->first + ":" + std::to_string(line) + ": " + std::to_string(v) + " does not fit in 32 bits");
    words.push_back(static_cast<uint32_t>(v));
  }
  if (words.empty()) return error(index, ops[1].column, found->first + " has no values in column " + std::to_string(*column));
  add_data(index, *file->at, std::move(words));
}

void Assembler::dy10_file(uint32_t index) {
  auto file = file_operands(index, 2, "DY10FILE takes an address and a quoted file name, as in DY10FILE Bcur, \"curve.dy10\"", "the DY10 file name");
  if (!file || !file->at || !file->name) return;
  auto ops = syntax_.operands_of(statements_[index]);
  auto found = find_file(index, *file->name, ops[1].column);
  if (!found) return;
  const std::string& bytes = found->second;
  if (bytes.empty() || bytes.size() % 4) return error(index, ops[1].column, found->first + " holds " + std::to_string(bytes.size()) + " bytes, not a whole number (> 0) of 32-bit words");
  std::vector<uint32_t> words(bytes.size() / 4);
  for (size_t k = 0; k < words.size(); ++k)
    for (int b = 0; b < 4; ++b) words[k] |= static_cast<uint32_t>(static_cast<unsigned char>(bytes[4 * k + b])) << (8 * b);
  // DDY decodes one bare image; a container (`vepro dy10 encode` of several columns) would fail only at run time.
  if (words.size() >= 2 && words[0] == dy10::kContainerMagic && words[1] == dy10::kContainerMagic2) {
    const uint32_t axes = words.size() > 3 ? words[3] : 0;
    return error(index, ops[1].column, found->first + " is a ΔY10 container of " + std::to_string(axes) + (axes == 1 ? " axis" : " axes") +
                                           ", not the bare image DDY decodes; write one axis with `vepro dy10 encode --axis NAME`");
  }
  add_data(index, *file->at, std::move(words));
}

void Assembler::loc(uint32_t index) {
  auto ops = syntax_.operands_of(statements_[index]);
  if (ops.empty()) {
    loc_ = {};
    return;
  }
  if (ops.size() != 3 || ops[0].kind != OperandKind::string || ops[0].name.empty())
    return error(index, statements_[index].mnemonic_column, "LOC takes a quoted file name, a line and a column, or nothing");
  auto line = evaluate(ops[1].expr, index, Context::value);
  auto column = evaluate(ops[2].expr, index, Context::value);
  if (!line || !column) return;
  if (*line < 1 || *line > UINT32_MAX || *column < 1 || *column > UINT32_MAX) return error(index, ops[1].column, "LOC line and column are 1-based 32-bit numbers");
  loc_ = {true, std::string(ops[0].name), static_cast<uint32_t>(*line), static_cast<uint32_t>(*column)};
}

}  // namespace vepro::assembler::pass
