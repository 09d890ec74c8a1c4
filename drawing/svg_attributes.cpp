// Readers for SVG attribute values (SVG 1.1 §4 data types, §7.6 transform lists, CSS colours for alpha).
#include "svg_attributes.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <numbers>

namespace vepro::drawing::svg {
namespace {

constexpr double kMaxMagnitude = 1e12;  // as in path data: keeps all later geometry finite

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f'; }
bool is_digit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }

class Reader {
 public:
  explicit Reader(std::string_view s) : s_(s) {}
  bool at_end() const { return pos_ >= s_.size(); }
  char peek() const { return at_end() ? '\0' : s_[pos_]; }
  std::size_t pos() const { return pos_; }
  void skip_space() {
    while (!at_end() && is_space(s_[pos_])) ++pos_;
  }
  void skip_separator() {
    skip_space();
    if (peek() == ',') ++pos_, skip_space();
  }
  bool consume(char c) {
    if (peek() != c) return false;
    ++pos_;
    return true;
  }
  [[noreturn]] void fail(const std::string& what) const { throw ValueError(pos_, what); }
  bool number_follows() const {
    const char c = peek();
    return is_digit(c) || c == '-' || c == '+' || c == '.';
  }
  std::string_view word() {
    const std::size_t start = pos_;
    while (!at_end() && std::isalpha(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    return s_.substr(start, pos_ - start);
  }
  std::string_view rest() const { return s_.substr(pos_); }

  double number() {
    const std::size_t start = pos_;
    std::size_t i = pos_;
    if (i < s_.size() && (s_[i] == '+' || s_[i] == '-')) ++i;
    const std::size_t mantissa = i;
    while (i < s_.size() && is_digit(s_[i])) ++i;
    if (i < s_.size() && s_[i] == '.') {
      ++i;
      while (i < s_.size() && is_digit(s_[i])) ++i;
    }
    if (i == mantissa || (i == mantissa + 1 && s_[mantissa] == '.')) fail("expected a number");
    if (i < s_.size() && (s_[i] == 'e' || s_[i] == 'E')) {
      std::size_t e = i + 1;
      if (e < s_.size() && (s_[e] == '+' || s_[e] == '-')) ++e;
      if (e < s_.size() && is_digit(s_[e])) {  // otherwise the e starts a unit (em, ex)
        while (e < s_.size() && is_digit(s_[e])) ++e;
        i = e;
      }
    }
    const std::size_t from = s_[start] == '+' ? start + 1 : start;
    double value = 0;
    const auto result = std::from_chars(s_.data() + from, s_.data() + i, value);
    if (result.ec != std::errc() || !std::isfinite(value) || std::fabs(value) > kMaxMagnitude)
      fail("number out of range (magnitude above 1e12)");
    pos_ = i;
    return value;
  }

 private:
  std::string_view s_;
  std::size_t pos_ = 0;
};

double radians(double degrees) { return degrees * std::numbers::pi / 180; }

// Alpha of an rgba()/hsla() colour or a #rgba / #rrggbbaa hex colour; 1 for anything else.
double alpha_of(std::string_view colour) {
  if (colour.size() == 5 && colour[0] == '#') return std::isxdigit(static_cast<unsigned char>(colour[4])) && colour[4] == '0' ? 0 : 1;
  if (colour.size() == 9 && colour[0] == '#') return colour.substr(7) == "00" ? 0 : 1;
  if (colour.starts_with("rgba(") || colour.starts_with("hsla(") || colour.starts_with("rgb(") ||
      colour.starts_with("hsl(")) {
    const auto close = colour.rfind(')');
    const auto last = colour.find_last_of(",/", close);
    if (close == std::string_view::npos || last == std::string_view::npos) return 1;
    const std::string_view a = trim(colour.substr(last + 1, close - last - 1));
    const std::string_view number = a.ends_with('%') ? a.substr(0, a.size() - 1) : a;
    double value = 1;
    if (std::from_chars(number.data(), number.data() + number.size(), value).ec != std::errc()) return 1;
    return value;
  }
  return 1;
}

}  // namespace

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

double parse_number(std::string_view value) {
  Reader r(value);
  r.skip_space();
  const double v = r.number();
  r.skip_space();
  if (!r.at_end()) r.fail("expected a number only");
  return v;
}

bool is_percentage(std::string_view value) { return trim(value).ends_with('%'); }

double parse_length(std::string_view value, double percent_base) {
  Reader r(value);
  r.skip_space();
  const double v = r.number();
  double scale = 1;
  if (r.consume('%')) {
    scale = percent_base / 100;
  } else {
    const std::string_view unit = r.word();
    if (unit.empty() || unit == "px") scale = 1;
    else if (unit == "in") scale = 96;
    else if (unit == "cm") scale = 96 / 2.54;
    else if (unit == "mm") scale = 96 / 25.4;
    else if (unit == "pt") scale = 96.0 / 72;
    else if (unit == "pc") scale = 16;
    else if (unit == "em") scale = 16;
    else if (unit == "ex") scale = 8;
    else throw ValueError(r.pos() - unit.size(), "unknown unit '" + std::string(unit) + "'");
  }
  r.skip_space();
  if (!r.at_end()) r.fail("unexpected text after the length");
  return v * scale;
}

std::vector<double> parse_numbers(std::string_view value) {
  Reader r(value);
  std::vector<double> out;
  r.skip_space();
  while (!r.at_end()) {
    out.push_back(r.number());
    r.skip_separator();
  }
  return out;
}

Affine parse_transform(std::string_view value) {
  Reader r(value);
  Affine result;
  r.skip_space();
  while (!r.at_end()) {
    const std::size_t name_at = r.pos();
    const std::string_view name = r.word();
    r.skip_space();
    if (!r.consume('(')) r.fail(name.empty() ? "expected a transform function" : "expected '(' after " + std::string(name));
    std::vector<double> args;
    r.skip_space();
    while (r.number_follows()) {
      args.push_back(r.number());
      r.skip_separator();
    }
    if (!r.consume(')')) r.fail("expected a number or ')'");
    const auto arity = [&](std::initializer_list<std::size_t> allowed) {
      for (std::size_t n : allowed)
        if (args.size() == n) return;
      throw ValueError(name_at, std::string(name) + "() has " + std::to_string(args.size()) + " arguments");
    };
    Affine t;
    if (name == "matrix") {
      arity({6});
      t = {args[0], args[1], args[2], args[3], args[4], args[5]};
    } else if (name == "translate") {
      arity({1, 2});
      t.e = args[0], t.f = args.size() == 2 ? args[1] : 0;
    } else if (name == "scale") {
      arity({1, 2});
      t.a = args[0], t.d = args.size() == 2 ? args[1] : args[0];
    } else if (name == "rotate") {
      arity({1, 3});
      const double c = std::cos(radians(args[0])), s = std::sin(radians(args[0]));
      t = {c, s, -s, c, 0, 0};
      if (args.size() == 3) t = Affine{1, 0, 0, 1, args[1], args[2]} * t * Affine{1, 0, 0, 1, -args[1], -args[2]};
    } else if (name == "skewX") {
      arity({1});
      t.c = std::tan(radians(args[0]));
    } else if (name == "skewY") {
      arity({1});
      t.b = std::tan(radians(args[0]));
    } else {
      throw ValueError(name_at, "unknown transform function '" + std::string(name) + "'");
    }
    result = result * t;
    r.skip_separator();
  }
  return result;
}

bool paints(std::string_view value) {
  value = trim(value);
  if (value == "none" || value == "transparent") return false;
  if (value.starts_with("url(")) {  // a paint server; its fallback after the url() decides when it is missing
    return true;
  }
  return alpha_of(value) > 0;
}

std::vector<std::pair<std::string_view, std::string_view>> parse_style(std::string_view value) {
  std::vector<std::pair<std::string_view, std::string_view>> out;
  while (!value.empty()) {
    const auto end = value.find(';');
    const std::string_view declaration = value.substr(0, end);
    value = end == std::string_view::npos ? std::string_view{} : value.substr(end + 1);
    const auto colon = declaration.find(':');
    if (colon == std::string_view::npos) continue;
    std::string_view v = trim(declaration.substr(colon + 1));
    if (const auto bang = v.find("!important"); bang != std::string_view::npos) v = trim(v.substr(0, bang));
    out.emplace_back(trim(declaration.substr(0, colon)), v);
  }
  return out;
}

}  // namespace vepro::drawing::svg
