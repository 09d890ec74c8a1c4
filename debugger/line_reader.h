// Interactive input with line editing, history and Tab completion (libedit, BSD-licensed).
#pragma once

#include <termios.h>

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace vepro::debugger {

class LineReader {
 public:
  // The words that may complete the one starting at `word_start` of `line` (everything typed before the cursor).
  using Completer = std::function<std::vector<std::string>(const std::string& line, size_t word_start)>;

  // `interrupt` is set by the program's SIGINT handler: Ctrl-C at the prompt then cancels the line typed so far.
  // `history_file` (when not empty) is read now and written back after every line.
  LineReader(std::string prompt, Completer completer = {}, std::atomic<bool>* interrupt = nullptr,
             std::string history_file = {});
  ~LineReader();  // gives the terminal back its own modes
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;
  // The next line typed (added to the history when not empty), or nothing at end of input (Ctrl-D, after
  // which a newline is printed so the shell's prompt starts on its own line).
  std::optional<std::string> read();

 private:
  std::string prompt_;
  Completer completer_;
  std::atomic<bool>* interrupt_;
  std::string history_file_;
  // A terminal's modes as found; between lines the reader keeps it without line buffering and echo (see
  // hold_keys in line_reader.cpp).
  std::optional<termios> terminal_;
  void hold_keys() const;
};

}  // namespace vepro::debugger
