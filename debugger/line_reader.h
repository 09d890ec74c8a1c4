// Interactive input with line editing and history (libedit, BSD-licensed).
#pragma once

#include <optional>
#include <string>

namespace vepro::debugger {

class LineReader {
 public:
  explicit LineReader(std::string prompt) : prompt_(std::move(prompt)) {}
  // The next line typed (added to the history when not empty), or nothing at end of input (Ctrl-D).
  std::optional<std::string> read();

 private:
  std::string prompt_;
};

}  // namespace vepro::debugger
