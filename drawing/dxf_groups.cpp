// DXF group pairs checked line by line: codes by the ranges of the DXF reference, numeric values with strtod.
#include "dxf_groups.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>

namespace vepro::drawing {
namespace {

enum class Value { text, number, unknown };

// What a group code's value is, by the DXF reference's ranges.
Value value_of(long code) {
  if (code >= -5 && code <= 9) return Value::text;
  if (code >= 10 && code <= 59) return Value::number;
  if (code >= 60 && code <= 99) return Value::number;
  if (code >= 100 && code <= 109) return Value::text;
  if (code >= 110 && code <= 149) return Value::number;
  if (code >= 160 && code <= 179) return Value::number;
  if (code >= 210 && code <= 239) return Value::number;
  if (code >= 270 && code <= 299) return Value::number;
  if (code >= 300 && code <= 369) return Value::text;
  if (code >= 370 && code <= 389) return Value::number;
  if (code >= 390 && code <= 399) return Value::text;
  if (code >= 400 && code <= 409) return Value::number;
  if (code >= 410 && code <= 419) return Value::text;
  if (code >= 420 && code <= 429) return Value::number;
  if (code >= 430 && code <= 439) return Value::text;
  if (code >= 440 && code <= 459) return Value::number;
  if (code >= 460 && code <= 469) return Value::number;
  if (code >= 470 && code <= 481) return Value::text;
  if (code == 999) return Value::text;
  if (code >= 1000 && code <= 1009) return Value::text;
  if (code >= 1010 && code <= 1071) return Value::number;
  return Value::unknown;
}

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

bool number(std::string_view s, double& value) {
  const std::string text(trimmed(s));
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(value);
}

// Digits with an optional sign, as dxflib's integer reading takes them whole; at most 5 digits (codes end at 1071).
bool group_code(std::string_view s, long& code) {
  s = trimmed(s);
  bool negative = false;
  if (!s.empty() && (s.front() == '-' || s.front() == '+')) negative = s.front() == '-', s.remove_prefix(1);
  if (s.empty() || s.size() > 5) return false;
  code = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
    code = code * 10 + (c - '0');
  }
  if (negative) code = -code;
  return true;
}

}  // namespace

void check_dxf_groups(std::string_view text) {
  const double pairs = static_cast<double>(text.size()) / 4 + 1;  // no file holds more pairs than this
  std::size_t at = 0, line = 1;
  std::string entity;
  bool vertex_seen = false;  // an LWPOLYLINE's first 10 after its count
  const auto next = [&](std::string_view& out) {
    if (at >= text.size()) return false;
    const std::size_t end = std::min(text.find('\n', at), text.size());
    out = text.substr(at, end - at);
    at = end + 1;
    return true;
  };
  std::string_view code_text, value_text;
  while (next(code_text)) {
    const std::size_t code_line = line;
    if (trimmed(code_text).empty() && at >= text.size()) break;  // the file's last line break
    long code = 0;
    if (!group_code(code_text, code))
      throw SvgError({code_line, 1}, "DXF: a group code (an integer) should stand here, not \"" +
                                         std::string(trimmed(code_text)).substr(0, 40) + "\"");
    const Value kind = value_of(code);
    if (kind == Value::unknown)
      throw SvgError({code_line, 1}, "DXF: " + std::to_string(code) + " is no DXF group code");
    if (!next(value_text))
      throw SvgError({code_line, 1}, "DXF: group code " + std::to_string(code) + " has no value: the file ends");
    line += 2;
    const std::size_t value_line = code_line + 1;
    if (code == 0) {
      entity = std::string(trimmed(value_text));
      vertex_seen = false;
      continue;
    }
    if (kind != Value::number) continue;
    double value = 0;
    if (!number(value_text, value))
      throw SvgError({value_line, 1}, "DXF: group " + std::to_string(code) + " of " + (entity.empty() ? "the file" : entity) +
                                          " should be a number, not \"" +
                                          std::string(trimmed(value_text)).substr(0, 40) + "\"");
    const bool count = (entity == "LWPOLYLINE" && code == 90) || (entity == "SPLINE" && code >= 72 && code <= 74) ||
                       (entity == "LEADER" && code == 76);
    if (count && !(value >= 0 && value <= pairs))
      throw SvgError({value_line, 1}, "DXF: " + entity + " announces " +
                                          std::string(trimmed(value_text)).substr(0, 40) + " points or knots: more than the file holds");
    if (entity == "LWPOLYLINE") {
      if (code == 90) vertex_seen = false;
      if (code == 10) vertex_seen = true;
      if (code == 42 && !vertex_seen)
        throw SvgError({value_line, 1}, "DXF: LWPOLYLINE gives a bulge (42) before its first vertex");
    }
  }
}

}  // namespace vepro::drawing
