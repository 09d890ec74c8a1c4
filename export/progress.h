// A terminal progress bar for long steps; silent unless its stream is a terminal (or it is told otherwise).
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

namespace vepro::output {

// Not thread-safe: advance it from one thread. Redraws only when the shown per-mille changes, so calling
// advance() per item is cheap. The destructor finishes the line.
class ProgressBar {
 public:
  enum class Display { kWhenTerminal, kAlways, kNever };

  ProgressBar(std::string label, std::uint64_t total, std::FILE* out = stderr, Display display = Display::kWhenTerminal);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  void advance(std::uint64_t items = 1);
  void finish();  // shows 100 % and ends the line (once)

 private:
  void draw();

  std::string label_;
  std::uint64_t total_, done_ = 0;
  std::FILE* out_;
  bool enabled_, finished_ = false;
  int shown_permille_ = -1;
};

}  // namespace vepro::output
