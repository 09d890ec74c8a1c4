// Interactive input with line editing, history and Tab completion (libedit, BSD-licensed).
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace vepro::debugger {

class LineReader {
 public:
  // The words that may complete the one starting at `word_start` of `line` (everything typed before the cursor).
  using Completer = std::function<std::vector<std::string>(const std::string& line, size_t word_start)>;

  explicit LineReader(std::string prompt, Completer completer = {})
      : prompt_(std::move(prompt)), completer_(std::move(completer)) {}
  // The next line typed (added to the history when not empty), or nothing at end of input (Ctrl-D).
  std::optional<std::string> read();

 private:
  std::string prompt_;
  Completer completer_;
};

}  // namespace vepro::debugger
