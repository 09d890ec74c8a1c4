// LineReader over libedit's readline interface; Tab asks the reader's Completer.
#include "debugger/line_reader.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>

#include <editline/readline.h>
#include <unistd.h>

namespace vepro::debugger {

namespace {

// readline's callbacks are plain functions: they reach the reader that is reading through these.
const LineReader::Completer* active_completer = nullptr;
std::vector<std::string> candidates;

char* next_candidate(const char*, int state) {
  static size_t next = 0;
  if (state == 0) next = 0;
  return next < candidates.size() ? strdup(candidates[next++].c_str()) : nullptr;
}

char** complete(const char* text, int start, int end) {
  rl_attempted_completion_over = 1;  // no file names when nothing matches: no command takes one but trace
  const std::string before(rl_line_buffer, static_cast<size_t>(std::max(end, 0)));
  candidates = (*active_completer)(before, static_cast<size_t>(std::max(start, 0)));
  if (candidates.empty()) return nullptr;
  return rl_completion_matches(text, next_candidate);
}

}  // namespace

LineReader::LineReader(std::string prompt, Completer completer, std::atomic<bool>* interrupt, std::string history_file)
    : prompt_(std::move(prompt)), completer_(std::move(completer)), interrupt_(interrupt),
      history_file_(std::move(history_file)) {
  using_history();
  stifle_history(1000);  // the file stays small
  if (!history_file_.empty()) read_history(history_file_.c_str());  // none yet is fine
  termios modes;
  if (isatty(STDIN_FILENO) && tcgetattr(STDIN_FILENO, &modes) == 0) terminal_ = modes;
  hold_keys();
}

LineReader::~LineReader() {
  if (terminal_) tcsetattr(STDIN_FILENO, TCSADRAIN, &*terminal_);
}

// Keys typed while a command runs, or before libedit has taken the terminal for the next line, would meet the
// terminal's own line discipline: a Ctrl-D there is its end of file, which libedit, switching to raw mode,
// then receives as a NUL byte, and the key is lost (one in twenty on a loaded machine, pressed just after the
// prompt). Between lines the terminal is therefore kept as libedit reads it, without line buffering or echo;
// libedit gives it back its modes as found at start-up after every line, so this is done again each time.
// Ctrl-C still raises SIGINT (ISIG stays), which stops a running command.
void LineReader::hold_keys() const {
  if (!terminal_) return;
  termios raw = *terminal_;
  raw.c_lflag &= static_cast<tcflag_t>(~(ICANON | ECHO));
  raw.c_cc[VMIN] = 1;
  raw.c_cc[VTIME] = 0;
  tcsetattr(STDIN_FILENO, TCSANOW, &raw);
}

std::optional<std::string> LineReader::read() {
  active_completer = completer_ ? &completer_ : nullptr;
  rl_attempted_completion_function = completer_ ? complete : nullptr;
  for (;;) {
    std::unique_ptr<char, decltype(&std::free)> line(readline(prompt_.c_str()), &std::free);
    hold_keys();
    if (!line && interrupt_ && interrupt_->exchange(false)) {  // Ctrl-C: readline gave up the line, not the input
      std::fputs("^C\n", stdout);
      std::fflush(stdout);
      continue;
    }
    active_completer = nullptr;
    if (!line) {
      std::fputs("\n", stdout);
      std::fflush(stdout);
      return std::nullopt;
    }
    std::string text(line.get());
    if (text.find_first_not_of(" \t") != std::string::npos) {
      add_history(line.get());
      if (!history_file_.empty()) write_history(history_file_.c_str());
    }
    return text;
  }
}

}  // namespace vepro::debugger
