// A recursive-descent parser that turns an expression into one evaluation closure per node.
#include "debugger/expression.h"

#include <cctype>
#include <stdexcept>

#include "debugger/stepper.h"
#include "isa/isa.h"

namespace vepro::debugger {

namespace {

using Eval = std::function<int64_t(const EvalContext&)>;

const periph::RegisterFile& registers(const EvalContext& c) { return registers_of(c.machine, c.kernel); }

const periph::Curve& curve(const EvalContext& c, int index) {
  const periph::RegisterFile& regs = registers(c);
  if (index < 0 || index >= regs.curve_count())
    throw std::invalid_argument("C(" + std::to_string(index) + ") is beyond NCR " + std::to_string(regs.curve_count()));
  return regs.c(index);
}

int32_t register_value(const EvalContext& c, int64_t index) {
  if (index < 0 || index >= periph::kRegisterCount)
    throw std::invalid_argument("R(" + std::to_string(index) + ") is outside R(0)..R(1023)");
  return registers(c).r(static_cast<int>(index));
}

int32_t memory_word(const EvalContext& c, int64_t address) {
  return static_cast<int32_t>(c.machine.mmu().memory().word(address));
}

std::optional<int> flag_index(const std::string& name) {
  for (size_t f = 0; f < std::size(isa::kFlagNames); ++f)
    if (isa::kFlagNames[f] == name) return static_cast<int>(f);
  return std::nullopt;
}

}  // namespace

// Bounds that keep parsing and evaluation (both recursive) far from the end of the stack.
constexpr int kMaxDepth = 256;      // nested parentheses, unary operators, @, Kk. and subscripts
constexpr int kMaxNodes = 2'000;    // operators and operands in all (a chain of + is evaluated recursively)

// Wrapping 64-bit arithmetic: the debugger shows what the bits hold rather than invoking undefined behaviour.
int64_t wrap(uint64_t v) { return static_cast<int64_t>(v); }

class Parser {
 public:
  Parser(const std::string& text, const Symbols& symbols) : text_(text), symbols_(symbols) {}

  Expression parse() {
    Eval e = logical_or();
    skip_space();
    if (pos_ != text_.size()) fail("unexpected '" + text_.substr(pos_, 1) + "'");
    return Expression(text_, std::move(e));
  }

  // A curve name at the current position: C(i) or C(i.n); the caller has seen "C(".
  CurveName curve_name() {
    CurveName name;
    skip_space();
    size_t start = pos_;
    int64_t index = number();
    if (index >= periph::kRegisterCount) {
      pos_ = start;
      fail("C(" + std::to_string(index) + ") is outside C(0)..C(" + std::to_string(periph::kRegisterCount - 1) + ")");
    }
    name.index = static_cast<int>(index);
    int64_t axis = accept(".") ? number() : 0;
    if (axis > periph::kMaxAxis) fail("axis " + std::to_string(axis) + " is outside 1..15");
    name.axis = static_cast<int>(axis);
    expect(")");
    if (name.axis < 0 || name.axis > periph::kMaxAxis) fail("axis " + std::to_string(name.axis) + " is outside 1..15");
    return name;
  }

  bool accept(std::string_view token) {
    skip_space();
    if (text_.compare(pos_, token.size(), token) != 0) return false;
    pos_ += token.size();
    return true;
  }
  bool at_end() {
    skip_space();
    return pos_ == text_.size();
  }
  [[noreturn]] void fail(const std::string& why) const {
    throw std::invalid_argument("column " + std::to_string(pos_ + 1) + ": " + why);
  }

 private:
  // One level of nesting for as long as it lives.
  struct Nested {
    explicit Nested(Parser& p) : parser(p) {
      if (++parser.depth_ > kMaxDepth)
        parser.fail("the expression nests deeper than " + std::to_string(kMaxDepth) + " levels");
    }
    ~Nested() { --parser.depth_; }
    Parser& parser;
  };
  void node() {
    if (++nodes_ > kMaxNodes) fail("the expression has more than " + std::to_string(kMaxNodes) + " operators and operands");
  }

  void skip_space() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }
  void expect(std::string_view token) {
    if (!accept(token)) fail("expected '" + std::string(token) + "'");
  }

  template <typename Next, typename Combine>
  Eval binary(Next next, std::initializer_list<std::string_view> operators, Combine combine) {
    Eval left = (this->*next)();
    for (;;) {
      std::optional<std::string_view> matched;
      for (std::string_view op : operators)
        if (accept(op)) {
          matched = op;
          break;
        }
      if (!matched) return left;
      node();
      Eval right = (this->*next)();
      left = [left, right, op = *matched, combine](const EvalContext& c) { return combine(op, left, right, c); };
    }
  }

  Eval logical_or() {
    return binary(&Parser::logical_and, {"||"},
                  [](auto, const Eval& a, const Eval& b, const EvalContext& c) -> int64_t { return a(c) || b(c); });
  }
  Eval logical_and() {
    return binary(&Parser::comparison, {"&&"},
                  [](auto, const Eval& a, const Eval& b, const EvalContext& c) -> int64_t { return a(c) && b(c); });
  }
  Eval comparison() {
    return binary(&Parser::additive, {"==", "!=", "<=", ">=", "<", ">"},
                  [](std::string_view op, const Eval& a, const Eval& b, const EvalContext& c) -> int64_t {
                    int64_t x = a(c), y = b(c);
                    if (op == "==") return x == y;
                    if (op == "!=") return x != y;
                    if (op == "<=") return x <= y;
                    if (op == ">=") return x >= y;
                    return op == "<" ? x < y : x > y;
                  });
  }
  Eval additive() {
    return binary(&Parser::multiplicative, {"+", "-"},
                  [](std::string_view op, const Eval& a, const Eval& b, const EvalContext& c) -> int64_t {
                    uint64_t x = static_cast<uint64_t>(a(c)), y = static_cast<uint64_t>(b(c));
                    return wrap(op == "+" ? x + y : x - y);
                  });
  }
  Eval multiplicative() {
    return binary(&Parser::unary, {"*", "/", "%"},
                  [](std::string_view op, const Eval& a, const Eval& b, const EvalContext& c) -> int64_t {
                    int64_t x = a(c), y = b(c);
                    if (op == "*") return wrap(static_cast<uint64_t>(x) * static_cast<uint64_t>(y));
                    if (y == 0) throw std::invalid_argument("division by zero");
                    if (y == -1) return op == "/" ? wrap(0 - static_cast<uint64_t>(x)) : 0;  // INT64_MIN / -1
                    return op == "/" ? x / y : x % y;
                  });
  }
  Eval unary() {
    Nested nested(*this);
    node();
    if (accept("-")) {
      Eval e = unary();
      return [e](const EvalContext& c) { return wrap(0 - static_cast<uint64_t>(e(c))); };
    }
    if (accept("!")) {
      Eval e = unary();
      return [e](const EvalContext& c) -> int64_t { return !e(c); };
    }
    return primary();
  }

  int64_t number() {
    skip_space();
    size_t start = pos_;
    int base = 10;
    if (text_.compare(pos_, 2, "0x") == 0 || text_.compare(pos_, 2, "0X") == 0) base = 16, pos_ += 2;
    size_t digits = pos_;
    uint64_t value = 0;
    while (pos_ < text_.size()) {
      char ch = static_cast<char>(std::tolower(static_cast<unsigned char>(text_[pos_])));
      int d = std::isdigit(static_cast<unsigned char>(ch)) ? ch - '0' : (ch >= 'a' && ch <= 'f') ? ch - 'a' + 10 : 99;
      if (d >= base) break;
      if (value > (UINT64_MAX - static_cast<uint64_t>(d)) / static_cast<uint64_t>(base)) {
        pos_ = start;
        fail("number too large: more than 64 bits");
      }
      value = value * static_cast<uint64_t>(base) + static_cast<uint64_t>(d);
      ++pos_;
    }
    if (pos_ == digits) {
      pos_ = start;
      fail("expected a number");
    }
    return wrap(value);  // above INT64_MAX: the two's complement value of the 64 bits
  }

  std::string identifier() {
    skip_space();
    size_t start = pos_;
    while (pos_ < text_.size() && (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_')) ++pos_;
    return text_.substr(start, pos_ - start);
  }

  static Eval in_kernel(int k, Eval e) {
    return [k, e](const EvalContext& c) {
      if (k >= c.machine.kernel_count())
        throw std::invalid_argument("kernel " + std::to_string(k) + " does not exist: the machine has kernels 0.." +
                                    std::to_string(c.machine.kernel_count() - 1));
      return e(EvalContext{c.machine, c.symbols, k});
    };
  }

  Eval curve_element(CurveName name) {
    expect("[");
    Eval index = logical_or();
    expect("]");
    return [name, index](const EvalContext& c) -> int64_t {
      const periph::Curve& cv = curve(c, name.index);
      int axis = name.axis;
      if (axis == 0) {
        if (cv.dimension() != 1)
          throw std::invalid_argument("C(" + std::to_string(name.index) + ") has " + std::to_string(cv.dimension()) +
                                      " axes: name one, C(i.n)[k]");
        for (int a = 1; a <= periph::kMaxAxis; ++a)
          if (cv.has_axis(a)) axis = a;
      }
      if (!cv.has_axis(axis))
        throw std::invalid_argument("C(" + std::to_string(name.index) + ") has no axis " + std::to_string(axis));
      int64_t k = index(c);
      if (k < 0 || static_cast<uint64_t>(k) >= cv.length())
        throw std::invalid_argument("element " + std::to_string(k) + " is beyond C(" + std::to_string(name.index) +
                                    ")'s " + std::to_string(cv.length()) + " points");
      return cv.at(axis, static_cast<size_t>(k));
    };
  }

  Eval primary() {
    Nested nested(*this);
    skip_space();
    if (pos_ == text_.size()) fail("expected an operand");
    if (accept("(")) {
      Eval e = logical_or();
      expect(")");
      return e;
    }
    if (accept("@")) {
      Eval address = primary();
      return [address](const EvalContext& c) -> int64_t { return memory_word(c, address(c)); };
    }
    if (std::isdigit(static_cast<unsigned char>(text_[pos_]))) {
      int64_t v = number();
      return [v](const EvalContext&) { return v; };
    }
    size_t start = pos_;
    std::string name = identifier();
    if (name.empty()) fail("unexpected '" + text_.substr(pos_, 1) + "'");
    if (name.size() > 1 && name[0] == 'K' && name.find_first_not_of("0123456789", 1) == std::string::npos && accept(".")) {
      if (name.size() > 3) fail("no kernel " + name.substr(1) + ": kernels are numbered 0..15");
      int k = std::stoi(name.substr(1));
      return in_kernel(k, primary());
    }
    if (name == "R" && accept("(")) {
      Eval index = logical_or();
      expect(")");
      return [index](const EvalContext& c) -> int64_t { return register_value(c, index(c)); };
    }
    if (name == "C" && accept("(")) return curve_element(curve_name());
    if (name == "len" && accept("(")) {
      if (!(identifier() == "C" && accept("("))) fail("len takes a curve register, len(C(i))");
      CurveName cn = curve_name();
      expect(")");
      return [cn](const EvalContext& c) -> int64_t { return static_cast<int64_t>(curve(c, cn.index).length()); };
    }
    if (const object::Symbol* s = symbols_.find(name)) {
      int64_t v = s->value;
      switch (s->kind) {
        case object::SymbolKind::def: return [v](const EvalContext& c) -> int64_t { return register_value(c, v); };
        case object::SymbolKind::equ: return [v](const EvalContext& c) -> int64_t { return memory_word(c, v); };
        case object::SymbolKind::label: return [v](const EvalContext&) { return v; };
      }
    }
    if (name == "S") return [](const EvalContext& c) -> int64_t { return registers(c).status(); };
    if (name == "P") return [](const EvalContext& c) -> int64_t { return c.machine.plc().word(); };
    if (name == "PC")
      return [](const EvalContext& c) -> int64_t {
        size_t pc = c.machine.kernel(c.kernel).pc();
        return pc < c.machine.code().size() ? c.machine.code().address(pc) : 0;
      };
    if (name.size() > 1 && name[0] == 'b' && name.find_first_not_of("01", 1) == std::string::npos) {
      if (name.size() > 65) fail("number too large: more than 64 bits");
      int64_t v = wrap(std::stoull(name.substr(1), nullptr, 2));
      return [v](const EvalContext&) { return v; };
    }
    if (auto f = flag_index(name)) {
      auto flag = static_cast<periph::Flag>(*f);
      return [flag](const EvalContext& c) -> int64_t { return registers(c).flag(flag); };
    }
    pos_ = start;
    fail("no symbol, register or flag '" + name + "'" + symbols_.suggestion(name));
  }

  const std::string& text_;
  const Symbols& symbols_;
  size_t pos_ = 0;
  int depth_ = 0;
  int nodes_ = 0;
};

Expression Expression::parse(const std::string& text, const Symbols& symbols) { return Parser(text, symbols).parse(); }

std::optional<CurveName> parse_curve_name(const std::string& text) {
  static const object::Program no_program;
  static const Symbols no_symbols(no_program, {});
  Parser p(text, no_symbols);
  std::optional<int> kernel;
  size_t dot = text.find('.');
  if (text.size() > 1 && text[0] == 'K' && dot != std::string::npos &&
      text.find_first_not_of("0123456789", 1) == dot) {
    if (dot > 3) throw std::invalid_argument("no kernel " + text.substr(1, dot - 1) + ": kernels are numbered 0..15");
    kernel = std::stoi(text.substr(1, dot - 1));
    p.accept(text.substr(0, dot + 1));
  }
  if (!p.accept("C(")) return std::nullopt;
  CurveName name = p.curve_name();
  name.kernel = kernel;
  if (!p.at_end()) p.fail("unexpected text after the curve register");
  return name;
}

}  // namespace vepro::debugger
