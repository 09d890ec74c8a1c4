// A terminal progress bar for long steps, and a job's stage line with its ETA; silent unless the stream is a terminal.
#pragma once

#include <chrono>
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

// A job's progress on one line: "vepro pocket: run  42 %, 3 s left" (the stage, its share done, the time left at
// the pace so far; a count where the stage's total is unknown). Drawn only when the stream is a terminal and only
// once the job has run `delay_seconds` (short jobs print nothing), at most ten times a second; the destructor
// clears the line. Not thread-safe: report from one thread.
class JobProgress {
 public:
  explicit JobProgress(std::string command, std::FILE* out = stderr, ProgressBar::Display display = ProgressBar::Display::kWhenTerminal,
                       double delay_seconds = 1.0);
  ~JobProgress();
  JobProgress(const JobProgress&) = delete;
  JobProgress& operator=(const JobProgress&) = delete;

  // A new stage of `total` items (0: unknown); `what` names them in a count ("setpoints").
  void stage(std::string name, std::uint64_t total = 0, std::string what = "");
  void set(std::uint64_t done);  // items of the stage done so far
  void clear();                  // erases the line (once something was drawn)

 private:
  using Clock = std::chrono::steady_clock;
  void draw(Clock::time_point now);

  std::string command_, stage_, what_;
  std::FILE* out_;
  bool enabled_, drawn_ = false;
  Clock::duration delay_;
  Clock::time_point start_, stage_start_, last_draw_{};
  std::uint64_t total_ = 0, done_ = 0;
  std::size_t width_ = 0;  // of the line drawn, to blank it
};

}  // namespace vepro::output
