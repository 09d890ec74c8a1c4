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

}  // namespace vepro::output
