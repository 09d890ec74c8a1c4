// Input files named on the command line: opened, or refused with `vepro <command>: error: <path>: cannot open
// for reading: <why>` (No such file or directory, Is a directory, Permission denied).
#pragma once

#include "export/stream_csv.h"
#include "file_error.h"

#include <fstream>
#include <iostream>
#include <string>
#include <vector>

namespace vepro::cli {

// Opens `path` into `in`; false (the error printed) when it cannot be read.
inline bool open_input(std::ifstream& in, const char* command, const std::string& path) {
  std::string why = unreadable_reason(path);
  if (why.empty()) {
    in.open(path, std::ios::binary);
    if (!in) why = errno_text();
  }
  if (!why.empty()) std::cerr << "vepro " << command << ": error: " << path << ": cannot open for reading: " << why << '\n';
  return why.empty();
}

// A setpoint stream CSV read whole into `stream`; false (the error printed, with the bad line) when it cannot be.
inline bool read_stream_file(std::vector<output::StreamPoint>& stream, const char* command, const std::string& path) {
  std::ifstream in;
  if (!open_input(in, command, path)) return false;
  try {
    stream = output::read_stream_csv(in);
  } catch (const output::StreamCsvError& e) {
    std::cerr << "vepro " << command << ": error: " << path << ":" << e.line << ": " << e.what() << '\n';
    return false;
  }
  return true;
}

}  // namespace vepro::cli
