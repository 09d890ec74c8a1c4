// Why a file named on the command line cannot be used, in the system's words: "No such file or directory",
// "Is a directory", "Permission denied".
#pragma once

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <string>

namespace vepro::cli {

// The text of `error` (errno after a failed open, read or write).
inline std::string errno_text(int error = errno) { return std::strerror(error); }

// Why `path` cannot be read as a file, or "" when it can be opened: a stream opens a directory without a
// complaint and then reads nothing, so a directory is named as such before it is opened.
inline std::string unreadable_reason(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return errno_text();
  if (S_ISDIR(st.st_mode)) return errno_text(EISDIR);
  return {};
}

}  // namespace vepro::cli
