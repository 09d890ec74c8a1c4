// Line parser: labels, mnemonics in listing or call form, flattened operands, expressions in reverse Polish order.
#include "assembler/syntax.h"

#include <algorithm>
#include <string>
#include <vector>

namespace vepro::assembler::detail {
namespace {

constexpr int kMaxNesting = 64;  // parentheses in one expression; deeper input is refused, not recursed into
constexpr size_t kMaxKeyword = 8;

bool is_alpha(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }
char upper(char c) { return c >= 'a' && c <= 'z' ? static_cast<char>(c - 'a' + 'A') : c; }

bool equals_upper(std::string_view word, std::string_view upper_text) {
  if (word.size() != upper_text.size()) return false;
  for (size_t k = 0; k < word.size(); ++k)
    if (upper(word[k]) != upper_text[k]) return false;
  return true;
}

bool is_binary_literal(std::string_view word) {
  if (word.size() < 2 || (word[0] != 'b' && word[0] != 'B')) return false;
  for (size_t k = 1; k < word.size(); ++k)
    if (word[k] != '0' && word[k] != '1') return false;
  return true;
}

// A word of up to 8 characters, uppercased and packed into an integer: keyword lookup without hashing strings.
uint64_t pack_upper(std::string_view word) {
  uint64_t key = 0;
  for (char c : word) key = key << 8 | static_cast<unsigned char>(upper(c));
  return key;
}

struct KeywordTable {
  std::vector<std::pair<uint64_t, Keyword>> entries;  // sorted by packed key
};

const KeywordTable& keywords() {
  static const KeywordTable table = [] {
    KeywordTable t;
    for (const isa::Row& r : isa::kRows) t.entries.push_back({pack_upper(r.mnemonic), {isa::rows_of(r.mnemonic), false, {}}});
    for (const isa::Alias& a : isa::kAliases) t.entries.push_back({pack_upper(a.alias), {isa::rows_of(a.alias), false, {}}});
    // detail::Directive lists the directives in the order of isa::kDirectives.
    static_assert(std::size(isa::kDirectives) == static_cast<size_t>(Directive::LOC) + 1);
    for (size_t k = 0; k < std::size(isa::kDirectives); ++k)
      t.entries.push_back({pack_upper(isa::kDirectives[k].name), {{}, true, static_cast<Directive>(k)}});
    std::sort(t.entries.begin(), t.entries.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    t.entries.erase(std::unique(t.entries.begin(), t.entries.end(), [](const auto& a, const auto& b) { return a.first == b.first; }), t.entries.end());
    return t;
  }();
  return table;
}

// A cursor over one line; columns are 1-based.
class Parser {
 public:
  Parser(std::string_view text, Syntax& syntax) : s_(text), syntax_(syntax) {}

  bool parse(Statement& st, ParseError& error) {
    try {
      parse_statement(st);
      return true;
    } catch (ParseError& e) {
      error = std::move(e);
      return false;
    }
  }

 private:
  std::string_view s_;
  size_t i_ = 0;
  size_t end_ = std::string_view::npos;  // a call form's closing parenthesis ends the operand list
  Syntax& syntax_;

  [[noreturn]] void fail(size_t at, std::string message) { throw ParseError{static_cast<uint32_t>(at + 1), std::move(message)}; }
  uint32_t column() const { return static_cast<uint32_t>(i_ + 1); }

  // The next significant character; 0 at the end of the line, a comment or the operand list's end.
  char peek() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\r')) ++i_;
    if (i_ >= s_.size() || s_[i_] == ';' || i_ == end_) return 0;
    return s_[i_];
  }
  bool accept(char c) {
    if (peek() != c) return false;
    ++i_;
    return true;
  }
  void expect(char c, const char* what) {
    if (!accept(c)) fail(i_, std::string("expected '") + c + "' " + what + found());
  }
  std::string found() {
    char c = peek();
    if (c == 0) return ", found the end of the line";
    if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) return ", found byte " + std::to_string(static_cast<unsigned char>(c));
    return std::string(", found '") + c + "'";
  }
  std::string_view identifier() {
    size_t start = i_;
    while (i_ < s_.size() && (is_alpha(s_[i_]) || is_digit(s_[i_]))) ++i_;
    return s_.substr(start, i_ - start);
  }
  std::string_view peek_identifier() {
    if (!is_alpha(peek())) return {};
    size_t save = i_;
    std::string_view id = identifier();
    i_ = save;
    return id;
  }
  // The character right after the identifier at the cursor (no space skipped).
  char after_identifier() {
    size_t k = i_;
    while (k < s_.size() && (is_alpha(s_[k]) || is_digit(s_[k]))) ++k;
    return k < s_.size() && k != end_ ? s_[k] : 0;
  }

  void parse_statement(Statement& st) {
    st.line_begin = s_.data();
    st.line_length = static_cast<uint32_t>(s_.size());
    // peek() reads 0 as the end of the line: a NUL would silently drop the rest of it.
    if (const size_t nul = s_.find('\0'); nul != std::string_view::npos) fail(nul, "a NUL byte in the line (the source must be text)");
    if (!is_alpha(peek())) {
      if (peek() != 0) fail(i_, "expected a label, mnemonic or directive" + found());
      return;
    }
    uint32_t col = column();
    std::string_view word = identifier();
    const Keyword* kw = find_keyword(word);
    if (kw && after_identifier_is_naming_directive()) {
      // `Neg DEF R(17)`, `Out EQU 0x0`: a reserved word in the name column, not a mnemonic with odd operands.
      fail(col - 1, "'" + std::string(word) + "' is a reserved word (" + (kw->is_directive ? "directive " : "mnemonic ") +
                        upper_text(word) + ") and cannot be a name");
    }
    if (const bool colon = accept(':'); colon || !kw) {
      if (word.size() > UINT16_MAX) fail(col - 1, "a name of more than 65535 characters");
      st.label_column = col;
      st.label_length = static_cast<uint16_t>(word.size());
      if (!is_alpha(peek())) {
        if (peek() != 0) fail(i_, "expected a mnemonic or directive after label '" + std::string(word) + "'" + found());
        st.bare_label = !colon;
        return;
      }
      const uint32_t label_col = col;
      col = column();
      const std::string_view label = word;
      word = identifier();
      kw = find_keyword(word);
      // Without a colon, two unknown words most likely mean a misspelt mnemonic, not a label.
      if (!kw && !colon) fail(label_col - 1, "unknown mnemonic or directive '" + std::string(label) + "'" + did_you_mean(label));
      if (!kw) fail(col - 1, "unknown mnemonic or directive '" + std::string(word) + "'" + did_you_mean(word));
    }
    st.mnemonic_column = col;
    st.mnemonic_length = static_cast<uint8_t>(word.size());  // keywords are at most 8 characters
    st.keyword = kw;
    st.first_operand = static_cast<uint32_t>(syntax_.operands.size());
    if (kw->is_directive) {
      st.kind = StatementKind::directive;
      st.directive = kw->directive;
      parse_directive_arguments(st.directive);
    } else {
      st.kind = StatementKind::instruction;
      parse_instruction_operands();
    }
    st.operand_count = static_cast<uint32_t>(syntax_.operands.size()) - st.first_operand;
  }

  // Whether the next word on the line is EQU, DEF or BGN, the directives that name their label.
  bool after_identifier_is_naming_directive() {
    const size_t save = i_;
    std::string_view next = peek_identifier();
    i_ = save;
    const Keyword* kw = find_keyword(next);
    return kw && kw->is_directive && (kw->directive == Directive::EQU || kw->directive == Directive::DEF || kw->directive == Directive::BGN);
  }
  static std::string upper_text(std::string_view word) {
    std::string u(word);
    for (char& c : u) c = upper(c);
    return u;
  }

  static std::string did_you_mean(std::string_view word) {
    std::string near = nearest_keyword(word);
    return near.empty() ? near : " (did you mean " + near + "?)";
  }

  // Listing form `MOV a,b` or call form `MOV(a, b)`; '.' separates operands as well as ','.
  void parse_instruction_operands() {
    if (peek() == '(') {
      size_t close = matching_parenthesis(i_);
      size_t after = close + 1;
      while (after < s_.size() && (s_[after] == ' ' || s_[after] == '\t' || s_[after] == '\r')) ++after;
      if (close != std::string_view::npos && (after >= s_.size() || s_[after] == ';')) {
        ++i_;
        end_ = close;
        if (peek() != 0) parse_operand_list();
        if (i_ != end_) fail(i_, "unexpected text in the call's operand list" + found());
        end_ = std::string_view::npos;
        i_ = close + 1;
        if (peek() != 0) fail(i_, "unexpected text after the call's closing parenthesis" + found());
        return;
      }
    }
    if (peek() != 0) parse_operand_list();
    if (peek() != 0) fail(i_, "unexpected text after the operands" + found());
  }

  size_t matching_parenthesis(size_t open) const {
    int depth = 0;
    for (size_t k = open; k < s_.size(); ++k) {
      char c = s_[k];
      if (c == ';') return std::string_view::npos;
      if (c == '(') ++depth;
      if (c == ')' && --depth == 0) return k;
    }
    return std::string_view::npos;
  }

  void parse_operand_list() {
    for (;;) {
      parse_operand();
      if (!accept(',') && !accept('.')) return;
    }
  }

  void push(const OperandSyntax& op) {
    if (syntax_.operands.size() >= UINT32_MAX / 2) fail(i_, "too many operands in one program");
    syntax_.operands.push_back(op);
  }

  void parse_operand() {
    OperandSyntax op;
    const char c = peek();
    op.column = column();
    if (c == '"') fail(i_, "a string is only allowed in directives");
    if (c == '@') {
      ++i_;
      op.kind = OperandKind::memory;
      op.expr = expression();
      return push(op);
    }
    if (c == '#') {
      ++i_;
      op.kind = OperandKind::value;
      op.expr = expression();
      return push(op);
    }
    std::string_view word = peek_identifier();
    if (word.empty() || is_binary_literal(word)) {
      op.kind = OperandKind::constant;
      op.expr = expression();
      return push(op);
    }
    const char next = after_identifier();
    if (next == '(' && equals_upper(word, "R")) {
      i_ += word.size();
      op.kind = OperandKind::reg;
      op.expr = parenthesized("after R");
      return push_with_steps(op);
    }
    if ((next == '(' && equals_upper(word, "C")) || (next == '.' && is_kernel_prefix(word))) return parse_curve(op);
    i_ += word.size();
    if (int f = find_flag(word); f >= 0 && !is_step_operator(peek())) {
      op.kind = OperandKind::flag;
      op.flag = static_cast<uint8_t>(f);
      return push(op);
    }
    op.kind = OperandKind::name;
    op.name = word;
    push_with_steps(op);
  }

  static bool is_step_operator(char c) { return c == '+' || c == '-' || c == '*' || c == '/'; }

  bool is_kernel_prefix(std::string_view word) const {
    if (word.size() < 2 || (word[0] != 'K' && word[0] != 'k')) return false;
    for (size_t k = 1; k < word.size(); ++k)
      if (!is_digit(word[k])) return false;
    return true;
  }

  // R(expr) or a name, optionally followed by + - * steps: a compound operand.
  void push_with_steps(OperandSyntax op) {
    if (!is_step_operator(peek())) return push(op);
    op.first_step = static_cast<uint32_t>(syntax_.steps.size());
    while (is_step_operator(peek())) {
      const char sign = s_[i_];
      if (sign == '/') fail(i_, "a compound operand (register or memory word with constants) supports +, - and *, not /");
      ++i_;
      syntax_.steps.push_back({sign, sign == '*' ? unary_expression() : term_expression()});
    }
    op.step_count = static_cast<uint32_t>(syntax_.steps.size()) - op.first_step;
    op.kind = OperandKind::compound;
    push(op);
  }

  void parse_curve(OperandSyntax& op) {
    op.kind = OperandKind::curve;
    std::string_view word = identifier();
    if (!equals_upper(word, "C")) {
      uint64_t k = 0;
      for (size_t d = 1; d < word.size() && k <= isa::kMaxKernel; ++d) k = k * 10 + static_cast<uint64_t>(word[d] - '0');
      if (k > isa::kMaxKernel) fail(op.column - 1, "kernel " + std::string(word) + " is beyond K15");
      op.kernel = static_cast<int>(k);
      expect('.', "after the kernel qualifier");
      if (!equals_upper(peek_identifier(), "C") || after_identifier() != '(') fail(i_, "expected C(i) after " + std::string(word) + ".");
      identifier();
    }
    expect('(', "after C");
    op.expr = expression();
    if (accept('.')) op.axis = expression();
    expect(')', "to close C(");
    push(op);
    if (accept('[')) {
      parse_operand();
      expect(']', "to close the element index");
    }
  }

  Expr parenthesized(const char* where) {
    expect('(', where);
    Expr e = expression();
    expect(')', where);
    return e;
  }

  void parse_directive_arguments(Directive d) {
    if (peek() == 0) return;
    for (;;) {
      OperandSyntax op;
      peek();
      op.column = column();
      if (peek() == '"') {
        op.kind = OperandKind::string;
        op.name = string_literal();
      } else if ((d == Directive::DEF || (d >= Directive::SFZ && d <= Directive::SHX)) && equals_upper(peek_identifier(), "R") && after_identifier() == '(') {
        identifier();
        op.kind = OperandKind::reg;
        op.expr = parenthesized("after R");
      } else {
        op.kind = OperandKind::value;
        op.expr = expression();
      }
      push(op);
      if (!accept(',')) break;
    }
    if (peek() != 0) fail(i_, "unexpected text after the directive's arguments" + found());
  }

  std::string_view string_literal() {
    size_t start = ++i_;
    while (i_ < s_.size() && s_[i_] != '"') ++i_;
    if (i_ >= s_.size()) fail(start - 1, "unterminated string");
    return s_.substr(start, i_++ - start);
  }

  // expression := term (('+'|'-') term)*
  Expr expression() {
    peek();
    Expr e{static_cast<uint32_t>(syntax_.nodes.size()), 0, column()};
    sum(0);
    e.size = static_cast<uint32_t>(syntax_.nodes.size()) - e.first;
    return e;
  }
  Expr term_expression() {
    peek();
    Expr e{static_cast<uint32_t>(syntax_.nodes.size()), 0, column()};
    product(0);
    e.size = static_cast<uint32_t>(syntax_.nodes.size()) - e.first;
    return e;
  }
  Expr unary_expression() {
    peek();
    Expr e{static_cast<uint32_t>(syntax_.nodes.size()), 0, column()};
    unary(0);
    e.size = static_cast<uint32_t>(syntax_.nodes.size()) - e.first;
    return e;
  }

  void emit(ExprOp op, uint32_t col, int64_t number = 0, std::string_view name = {}) {
    syntax_.nodes.push_back({op, col, number, name});
  }

  void sum(int depth) {
    product(depth);
    for (;;) {
      const uint32_t col = column();
      if (accept('+')) {
        product(depth);
        emit(ExprOp::add, col);
      } else if (accept('-')) {
        product(depth);
        emit(ExprOp::subtract, col);
      } else {
        return;
      }
    }
  }
  void product(int depth) {
    unary(depth);
    for (;;) {
      const uint32_t col = column();
      if (accept('*')) {
        unary(depth);
        emit(ExprOp::multiply, col);
      } else if (accept('/')) {
        unary(depth);
        emit(ExprOp::divide, col);
      } else {
        return;
      }
    }
  }
  void unary(int depth) {
    if (depth > kMaxNesting) fail(i_, "expression nested deeper than 64 levels");
    peek();
    const uint32_t col = column();
    if (accept('-')) {
      unary(depth + 1);
      emit(ExprOp::negate, col);
      return;
    }
    if (accept('+')) return unary(depth + 1);
    primary(depth);
  }
  void primary(int depth) {
    const char c = peek();
    const uint32_t col = column();
    if (accept('(')) {
      sum(depth + 1);
      expect(')', "to close the parenthesis");
      return;
    }
    if (accept('#')) {
      if (!is_alpha(peek())) fail(i_, "expected a name after '#'" + found());
      emit(ExprOp::value_of, col, 0, identifier());
      return;
    }
    if (is_digit(c)) return emit(ExprOp::number, col, number());
    if (is_alpha(c)) {
      std::string_view word = identifier();
      if (is_binary_literal(word)) return emit(ExprOp::number, col, digits(word.substr(1), 2, col));
      return emit(ExprOp::name, col, 0, word);
    }
    fail(i_, "expected a number, a name or '('" + found());
  }

  int64_t number() {
    const uint32_t col = column();
    std::string_view word = identifier();  // digits and letters: 0x1F, 0b101, 42
    if (word.size() > 2 && word[0] == '0' && (word[1] == 'x' || word[1] == 'X')) return digits(word.substr(2), 16, col);
    if (word.size() > 2 && word[0] == '0' && (word[1] == 'b' || word[1] == 'B')) return digits(word.substr(2), 2, col);
    return digits(word, 10, col);
  }

  int64_t digits(std::string_view text, int base, uint32_t col) {
    int64_t v = 0;
    for (char ch : text) {
      int d = is_digit(ch) ? ch - '0' : (upper(ch) >= 'A' && upper(ch) <= 'F') ? upper(ch) - 'A' + 10 : 99;
      if (d >= base) fail(col - 1, "'" + std::string(text) + "' is not a valid base-" + std::to_string(base) + " number");
      if (v > (INT64_MAX - d) / base) fail(col - 1, "number '" + std::string(text) + "' is too large");
      v = v * base + d;
    }
    return v;
  }
};

}  // namespace

const Keyword* find_keyword(std::string_view word) {
  if (word.empty() || word.size() > kMaxKeyword) return nullptr;
  const uint64_t key = pack_upper(word);
  const auto& entries = keywords().entries;
  auto it = std::lower_bound(entries.begin(), entries.end(), key, [](const auto& e, uint64_t k) { return e.first < k; });
  return it != entries.end() && it->first == key ? &it->second : nullptr;
}

// Optimal string alignment distance (insertions, deletions, substitutions, adjacent transpositions), any case.
static size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<size_t> before(b.size() + 1), previous(b.size() + 1), current(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) previous[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    current[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const bool same = upper(a[i - 1]) == upper(b[j - 1]);
      current[j] = std::min({previous[j] + 1, current[j - 1] + 1, previous[j - 1] + (same ? 0 : 1)});
      if (i > 1 && j > 1 && upper(a[i - 1]) == upper(b[j - 2]) && upper(a[i - 2]) == upper(b[j - 1]))
        current[j] = std::min(current[j], before[j - 2] + 1);
    }
    before.swap(previous);
    previous.swap(current);
  }
  return previous[b.size()];
}

std::string nearest_keyword(std::string_view word) {
  const size_t limit = word.size() >= 5 ? 2 : 1;
  std::string best;
  size_t best_distance = limit + 1;
  auto consider = [&](std::string_view name) {
    if (name.size() > word.size() + limit || word.size() > name.size() + limit) return;
    const size_t d = edit_distance(word, name);
    if (d < best_distance) best_distance = d, best = std::string(name);
  };
  for (const isa::Row& r : isa::kRows) consider(r.mnemonic);
  for (const isa::Alias& a : isa::kAliases) consider(a.alias);
  for (const auto& d : isa::kDirectives) consider(d.name);
  return best_distance == 0 ? std::string() : best;
}

int find_flag(std::string_view word) {
  for (size_t f = 0; f < std::size(isa::kFlagNames); ++f)
    if (equals_upper(word, isa::kFlagNames[f])) return static_cast<int>(f);
  return -1;
}

bool is_reserved(std::string_view name) {
  bool kernel_prefix = name.size() >= 2 && (name[0] == 'K' || name[0] == 'k');
  for (size_t k = 1; k < name.size() && kernel_prefix; ++k) kernel_prefix = is_digit(name[k]);
  return find_keyword(name) || find_flag(name) >= 0 || is_binary_literal(name) || kernel_prefix;
}

bool parse_line(std::string_view text, Statement& statement, Syntax& syntax, ParseError& error) {
  const size_t nodes = syntax.nodes.size(), operands = syntax.operands.size(), steps = syntax.steps.size();
  Parser parser(text, syntax);
  if (parser.parse(statement, error)) return true;
  syntax.nodes.resize(nodes);
  syntax.operands.resize(operands);
  syntax.steps.resize(steps);
  Statement empty;
  empty.file = statement.file;
  empty.line = statement.line;
  empty.line_begin = text.data();
  empty.line_length = static_cast<uint32_t>(text.size());
  statement = empty;
  return false;
}

}  // namespace vepro::assembler::detail
