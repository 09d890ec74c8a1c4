// "1 level", "2 levels": a count with its noun in the right number, for every count vepro prints.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace vepro::output {

// The plural is given, not derived: English nouns do not all take an "s" ("1 entry", "2 entries").
inline std::string counted(std::size_t n, std::string_view one, std::string_view many) {
  return std::to_string(n) + ' ' + std::string(n == 1 ? one : many);
}

}  // namespace vepro::output
