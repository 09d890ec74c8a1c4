// Reading DAP request arguments strictly (a wrong type is the request's error, never a crash) and small encodings.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "debugger/dap/adapter.h"

namespace vepro::debugger::dap {

inline const json* member(const json& object, const char* key) {
  if (!object.is_object()) return nullptr;
  auto it = object.find(key);
  return it == object.end() || it->is_null() ? nullptr : &*it;
}

inline int integer(const json& a, const char* key, int fallback) {
  const json* v = member(a, key);
  if (!v) return fallback;
  if (!v->is_number_integer()) throw RequestError(std::string("\"") + key + "\" must be an integer");
  int64_t n = v->get<int64_t>();
  if (n < INT32_MIN || n > INT32_MAX) throw RequestError(std::string("\"") + key + "\" is out of range");
  return static_cast<int>(n);
}

inline int64_t integer64(const json& a, const char* key, int64_t fallback) {
  const json* v = member(a, key);
  if (!v) return fallback;
  if (!v->is_number_integer() || (v->is_number_unsigned() && v->get<uint64_t>() > INT64_MAX))
    throw RequestError(std::string("\"") + key + "\" must be an integer");
  return v->get<int64_t>();
}

inline std::string string(const json& a, const char* key, const std::string& fallback) {
  const json* v = member(a, key);
  if (!v) return fallback;
  if (!v->is_string()) throw RequestError(std::string("\"") + key + "\" must be a string");
  return v->get<std::string>();
}

inline bool boolean(const json& a, const char* key, bool fallback) {
  const json* v = member(a, key);
  if (!v) return fallback;
  if (!v->is_boolean()) throw RequestError(std::string("\"") + key + "\" must be true or false");
  return v->get<bool>();
}

inline const json& member_array(const json& a, const char* key) {
  static const json empty = json::array();
  const json* v = member(a, key);
  if (!v) return empty;
  if (!v->is_array()) throw RequestError(std::string("\"") + key + "\" must be an array");
  return *v;
}

inline const json& member_object(const json& a, const char* key) {
  const json* v = member(a, key);
  if (!v || !v->is_object()) throw RequestError(std::string("\"") + key + "\" must be an object");
  return *v;
}

// Checks that element `i` of the list `list` is an object holding `key` (which the specification requires).
inline void needs(const json& element, const char* list, size_t i, const char* key) {
  const std::string where = std::string(list) + "[" + std::to_string(i) + "]";
  if (!element.is_object()) throw RequestError(where + " must be an object");
  if (!member(element, key)) throw RequestError(where + " needs \"" + key + "\"");
}

inline std::vector<std::string> strings(const json& a, const char* key) {
  std::vector<std::string> out;
  for (const json& s : member_array(a, key)) {
    if (!s.is_string()) throw RequestError(std::string("\"") + key + "\" must hold strings");
    out.push_back(s.get<std::string>());
  }
  return out;
}

inline std::string hex(uint32_t v) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%08x", v);
  return text;
}

// A memoryReference: a code or byte address, "0x..." or decimal.
inline int64_t address(const json& a, const char* key) {
  const std::string text = string(a, key, "");
  size_t used = 0;
  uint64_t v = 0;
  try {
    v = std::stoull(text, &used, 0);
  } catch (const std::exception&) {
    used = 0;
  }
  if (text.empty() || used != text.size() || v > UINT32_MAX) throw RequestError("\"" + std::string(key) + "\" '" + text.substr(0, 40) + "' is not an address");
  return static_cast<int64_t>(v);
}

inline std::string base64(const std::string& bytes) {
  static const char digits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    uint32_t n = static_cast<uint8_t>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) n |= static_cast<uint8_t>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) n |= static_cast<uint8_t>(bytes[i + 2]);
    out += digits[n >> 18 & 63];
    out += digits[n >> 12 & 63];
    out += i + 1 < bytes.size() ? digits[n >> 6 & 63] : '=';
    out += i + 2 < bytes.size() ? digits[n & 63] : '=';
  }
  return out;
}

}  // namespace vepro::debugger::dap
