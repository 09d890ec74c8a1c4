// Progress bar drawing with carriage returns, enabled for terminals only by default.
#include "progress.h"

#include <algorithm>
#include <unistd.h>

namespace vepro::output {

ProgressBar::ProgressBar(std::string label, std::uint64_t total, std::FILE* out, Display display)
    : label_(std::move(label)),
      total_(total),
      out_(out),
      enabled_(display == Display::kAlways || (display == Display::kWhenTerminal && isatty(fileno(out)))) {
  draw();
}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::advance(std::uint64_t items) {
  done_ = std::min(total_, done_ + items);
  draw();
}

void ProgressBar::finish() {
  if (finished_) return;
  done_ = total_;
  draw();
  if (enabled_) std::fputc('\n', out_);
  finished_ = true;
}

void ProgressBar::draw() {
  if (!enabled_ || finished_) return;
  const int permille = total_ == 0 ? 1000 : static_cast<int>(done_ * 1000 / total_);
  if (permille == shown_permille_) return;
  shown_permille_ = permille;
  constexpr int kWidth = 30;
  const int filled = permille * kWidth / 1000;
  std::fprintf(out_, "\r%s [%s%s] %3d.%d %%", label_.c_str(), std::string(filled, '#').c_str(),
               std::string(kWidth - filled, '.').c_str(), permille / 10, permille % 10);
  std::fflush(out_);
}

JobProgress::JobProgress(std::string command, std::FILE* out, ProgressBar::Display display, double delay_seconds)
    : command_(std::move(command)),
      out_(out),
      enabled_(display == ProgressBar::Display::kAlways || (display == ProgressBar::Display::kWhenTerminal && isatty(fileno(out)))),
      delay_(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(delay_seconds))),
      start_(Clock::now()),
      stage_start_(start_) {}

JobProgress::~JobProgress() { clear(); }

void JobProgress::stage(std::string name, std::uint64_t total, std::string what) {
  stage_ = std::move(name), what_ = std::move(what);
  total_ = total, done_ = 0;
  stage_start_ = Clock::now();
  if (enabled_) draw(stage_start_);
}

void JobProgress::set(std::uint64_t done) {
  done_ = done;
  if (!enabled_) return;  // the clock costs tens of nanoseconds: fine per block of setpoints
  const Clock::time_point now = Clock::now();
  if (now - last_draw_ >= std::chrono::milliseconds(100)) draw(now);
}

void JobProgress::draw(Clock::time_point now) {
  if (now - start_ < delay_) return;
  last_draw_ = now;
  std::string line = "vepro " + command_ + ": " + stage_;
  char text[96];
  if (total_ > 0) {
    // An estimated total may be passed: the share stays below 100 % until the stage ends.
    const double share = std::min(0.99, double(done_) / double(total_));
    std::snprintf(text, sizeof text, " %3d %%", static_cast<int>(share * 100));
    line += text;
    const double elapsed = std::chrono::duration<double>(now - stage_start_).count();
    if (share > 0.01 && elapsed > 0.5) {
      std::snprintf(text, sizeof text, ", %.0f s left", elapsed * (1 - share) / share);
      line += text;
    }
  } else if (done_ > 0) {
    std::snprintf(text, sizeof text, " %llu %s", static_cast<unsigned long long>(done_), what_.c_str());
    line += text;
  }
  const std::size_t width = line.size();
  if (width < width_) line.append(width_ - width, ' ');  // blank what a longer line left
  width_ = width;
  std::fprintf(out_, "\r%s", line.c_str());
  std::fflush(out_);
  drawn_ = true;
}

void JobProgress::clear() {
  if (!drawn_) return;
  std::fprintf(out_, "\r%s\r", std::string(width_, ' ').c_str());
  std::fflush(out_);
  drawn_ = false;
}

}  // namespace vepro::output
