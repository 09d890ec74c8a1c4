// The VEPRO assembler: source text (listing or call form) to an object::Program, with located diagnostics.
#pragma once

#include "object/program.h"

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace vepro::assembler {

struct Diagnostic {
  enum class Severity { error, warning };
  Severity severity = Severity::error;
  std::string file;         // as opened: the main file's name as given, includes as resolved
  uint32_t line = 0;        // 1-based; 0 when the diagnostic is about the whole file
  uint32_t column = 0;      // 1-based byte column
  std::string message;
  std::string source_line;  // the offending line, for the caret display
};

// "file:line:col: error: message" followed by the source line and a caret line.
std::string format(const Diagnostic& diagnostic);

// Reads a file for INCLUDE, DATAFILE and DY10FILE; nullopt when it cannot be read.
using FileReader = std::function<std::optional<std::string>(const std::string& path)>;

struct Options {
  std::vector<std::string> include_dirs;  // searched after the including file's own directory
  FileReader read_file;                   // default: the file system
  bool listing = false;                   // fill Result::listing
};

struct Result {
  std::optional<object::Program> program;  // present exactly when there are no errors
  std::vector<Diagnostic> diagnostics;     // errors and warnings in source order
  std::string listing;                     // address, encoding words, source line (when asked for)
  bool ok() const { return program.has_value(); }
  size_t error_count() const;
};

// Assembles `source`, whose name (for diagnostics and the line table) is `file_name`.
Result assemble(std::string_view source, const std::string& file_name, const Options& options = {});

// Reads and assembles a file; an unreadable file is reported as a diagnostic.
Result assemble_file(const std::string& path, const Options& options = {});

// Reads a whole file; nullopt when it cannot be opened or read.
std::optional<std::string> read_whole_file(const std::string& path);

}  // namespace vepro::assembler
