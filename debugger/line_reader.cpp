// LineReader over libedit's readline interface.
#include "debugger/line_reader.h"

#include <cstdlib>
#include <memory>

#include <editline/readline.h>

namespace vepro::debugger {

std::optional<std::string> LineReader::read() {
  std::unique_ptr<char, decltype(&std::free)> line(readline(prompt_.c_str()), &std::free);
  if (!line) return std::nullopt;
  std::string text(line.get());
  if (text.find_first_not_of(" \t") != std::string::npos) add_history(line.get());
  return text;
}

}  // namespace vepro::debugger
