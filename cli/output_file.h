// Output files named on the command line: "-" is standard output, and an output may not be one of the inputs.
#pragma once

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iostream>
#include <string>
#include <system_error>

namespace vepro::cli {

inline bool is_stdout(const std::string& path) { return path == "-"; }

// Whether `a` and `b` name one file: the same file when both exist, else the same normalised path.
inline bool same_file(const std::string& a, const std::string& b) {
  namespace fs = std::filesystem;
  std::error_code ea, eb;
  if (fs::exists(a, ea) && fs::exists(b, eb)) return fs::equivalent(a, b, ea) && !ea;
  const fs::path ca = fs::weakly_canonical(fs::absolute(a), ea), cb = fs::weakly_canonical(fs::absolute(b), eb);
  return !ea && !eb && ca == cb;
}

// Refuses (prints why, returns false) an output that would overwrite one of `inputs`. "-" and "" never do.
// Options declared with file_options.h are checked while parsing; this is for names a command derives itself.
inline bool output_spares_inputs(const char* command, const char* option, const std::string& output,
                                 std::initializer_list<const std::string*> inputs) {
  if (output.empty() || is_stdout(output)) return true;
  for (const std::string* input : inputs)
    if (!input->empty() && !is_stdout(*input) && same_file(output, *input)) {
      std::cerr << "vepro " << command << ": error: " << option << ' ' << output << " would overwrite the input "
                << *input << '\n';
      return false;
    }
  return true;
}

// The stream behind an output option: standard output for "-", else the named file (truncated).
class OutputFile {
 public:
  explicit OutputFile(const std::string& path) : path_(path) {
    if (!is_stdout(path_)) file_.open(path_, std::ios::binary | std::ios::trunc);
    if (!is_open()) open_errno_ = errno;
  }
  bool is_open() const { return is_stdout(path_) || file_.is_open(); }
  // Why the file did not open ("No such file or directory", "Is a directory", "Permission denied").
  std::string why() const { return std::strerror(open_errno_); }
  std::ostream& stream() { return is_stdout(path_) ? std::cout : file_; }
  // For messages: the file's name, or "standard output".
  std::string name() const { return is_stdout(path_) ? "standard output" : path_; }
  // Flushes (and closes a file); false when some of it could not be written.
  bool finish() {
    if (is_stdout(path_)) return static_cast<bool>(std::cout.flush());
    file_.close();
    return !file_.fail();
  }

 private:
  std::string path_;
  std::ofstream file_;
  int open_errno_ = 0;
};

}  // namespace vepro::cli
