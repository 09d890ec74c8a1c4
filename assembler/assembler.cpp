// The assembler's driver and public entry points: runs the passes (passes.h) over a source or a file and
// formats their diagnostics.
#include "assembler/assembler.h"

#include "assembler/passes.h"

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace vepro::assembler {
namespace pass {

void Assembler::diagnose(Diagnostic::Severity severity, uint32_t statement, uint32_t column, std::string message) {
  const Statement& st = statements_[statement];
  diagnostics_.push_back({(uint64_t{statement} + 1) << 20 | std::min<uint32_t>(column, 0xFFFFF),
                          Diagnostic{severity, files_[st.file].name, st.line, column, std::move(message), std::string(st.text())}});
  if (severity == Diagnostic::Severity::error) ++error_count_;
}

std::string Assembler::where(uint32_t statement) const {
  const Statement& st = statements_[statement];
  return files_[st.file].name + ":" + std::to_string(st.line);
}

}  // namespace pass

using pass::Assembler;

std::string format(const Diagnostic& d) {
  std::string out = d.file;
  if (d.line) out += ":" + std::to_string(d.line) + ":" + std::to_string(d.column);
  out += d.severity == Diagnostic::Severity::error ? ": error: " : ": warning: ";
  out += d.message;
  out += '\n';
  if (d.line) {
    out += d.source_line;
    out += '\n';
    for (size_t k = 0; k + 1 < d.column && k < d.source_line.size(); ++k) out += d.source_line[k] == '\t' ? '\t' : ' ';
    out += "^\n";
  }
  return out;
}

size_t Result::error_count() const {
  return static_cast<size_t>(std::count_if(diagnostics.begin(), diagnostics.end(), [](const Diagnostic& d) { return d.severity == Diagnostic::Severity::error; }));
}

Result assemble(std::string_view source, const std::string& file_name, const Options& options) {
  return Assembler(options).run(source, file_name);
}

Result assemble_file(const std::string& path, const Options& options) {
  const FileReader& reader = options.read_file ? options.read_file : FileReader(read_whole_file);
  errno = 0;
  auto text = reader(path);
  if (!text) {
    const int error = errno;  // set by the open or read that failed
    Result result;
    result.diagnostics.push_back({Diagnostic::Severity::error, path, 0, 0,
                                  error ? "cannot read the file: " + std::string(std::strerror(error)) : "cannot read the file", {}});
    return result;
  }
  return assemble(*text, path, options);
}

std::optional<std::string> read_whole_file(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");  // a directory opens, and its first read fails with EISDIR
  if (!f) return std::nullopt;
  std::string text;
  char buf[1 << 16];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
  const bool failed = std::ferror(f);
  std::fclose(f);
  if (failed) return std::nullopt;
  return text;
}

}  // namespace vepro::assembler
