// --max-steps as every command that runs the VM reads it: decimal digits only, 0..2^63-1.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace vepro::cli {

// CLI11's own integer parsing would wrap -1 and saturate 2^64 and 1e23 into a limit that never comes.
// Throws std::invalid_argument naming the value and the range.
inline uint64_t parse_max_steps(const std::string& text) {
  constexpr uint64_t kMax = static_cast<uint64_t>(INT64_MAX);
  uint64_t v = 0;
  bool ok = !text.empty() && text.size() <= 19;
  for (char c : text) {
    if (c < '0' || c > '9') ok = false;
    else if (ok) v = v * 10 + static_cast<uint64_t>(c - '0');
  }
  if (!ok || v > kMax)
    throw std::invalid_argument(text + " is not a whole number in 0..9223372036854775807 (0: no limit)");
  return v;
}

// A CLI11 validator with the same rule, so the error comes at parse time with exit 2.
inline std::string check_max_steps(const std::string& text) {
  try {
    parse_max_steps(text);
    return {};
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
}

}  // namespace vepro::cli
