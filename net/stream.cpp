// The setpoint table check, the feed interpolator and the setpoint CSV.
#include "net/stream.h"

#include "net/messages.h"
#include "peripherals/curve.h"

namespace vepro::net {

std::optional<std::string> SetpointTable::check() const {
  if (axes < 1 || axes > kMaxAxes) return "axis count " + std::to_string(axes) + " outside 1.." + std::to_string(kMaxAxes);
  if (values.size() % width() != 0) {
    return std::to_string(values.size()) + " values are not whole rows of " + std::to_string(width());
  }
  return std::nullopt;
}

FeedInterpolator::FeedInterpolator(std::shared_ptr<const SetpointTable> table) : table_(std::move(table)) {
  if (table_->rows() > 0) phase_.emplace(table_->rows(), kFeedMax);
}

bool FeedInterpolator::holds(int32_t feed_permille) const {
  return started_ && (feed_permille == 0 || (feed_permille < 0 && phase_->at_start()));
}

bool FeedInterpolator::next(int32_t feed_permille, std::span<int64_t> row) {
  if (!phase_) return false;
  if (!started_) {
    started_ = true;
    put(0, row);
    return true;
  }
  if (phase_->at_end()) return false;
  const auto phase_of = [](const dy10::Interpolator& p) { return static_cast<int64_t>(p.index()) * p.f_max() + p.fraction(); };
  const int64_t before = phase_of(*phase_);
  phase_->tick(feed_permille);
  const int64_t after = phase_of(*phase_);
  const size_t index = phase_->index();
  const bool on_sample = phase_->fraction() == 0;
  // |feed| <= f_max, so a tick reaches at most one setpoint: the one in (before, after] going forwards, in
  // [after, before) going back.
  std::optional<size_t> reached;
  if (after > before) {
    move_ = on_sample ? index : index + 1;
    if (static_cast<int64_t>(index) * kFeedMax > before) reached = index;
  } else if (after < before) {
    move_ = index + 1;
    const size_t ahead = on_sample ? index : index + 1;  // the first setpoint at or after `after`
    if (static_cast<int64_t>(ahead) * kFeedMax < before) reached = ahead;
  }
  put(reached, row);
  return true;
}

void FeedInterpolator::put(std::optional<size_t> reached, std::span<int64_t> row) const {
  const size_t index = phase_->index();
  const auto here = table_->row(index);
  const size_t axes = static_cast<size_t>(table_->axes);
  row[0] = static_cast<int64_t>(index);
  for (size_t a = 1; a <= axes; ++a) {
    // At the last setpoint the fraction is 0 and the row after it is not read.
    row[a] = phase_->fraction() == 0 ? here[a] : phase_->interpolate(here[a], table_->row(index + 1)[a]);
  }
  const auto move = table_->row(move_);
  row[axes + 1] = move[axes + 1];
  const bool event = reached && (table_->row(*reached)[axes + 2] & kEventFlag);
  row[axes + 2] = (move[axes + 2] & kRapidFlag) | (event ? kEventFlag : 0);
  row[axes + 3] = event ? table_->row(*reached)[axes + 3] : 0;
}

void write_csv_header(std::ostream& out, int axes) {
  out << 't';
  for (int a = 1; a <= axes; ++a) out << ',' << periph::axis_name(a);
  out << ",plc,rapid,event\n";
}

void write_csv_rows(std::ostream& out, uint64_t first_sequence, std::span<const int64_t> values, size_t width) {
  const size_t axes = width - 4;
  for (size_t at = 0; at + width <= values.size(); at += width) {
    const auto row = values.subspan(at, width);
    out << first_sequence++;
    for (size_t a = 1; a <= axes; ++a) out << ',' << row[a];
    const int64_t flags = row[axes + 2];
    out << ',' << row[axes + 1] << ',' << (flags & kRapidFlag ? 1 : 0) << ',';
    if (flags & kEventFlag) out << row[axes + 3];
    out << '\n';
  }
}

}  // namespace vepro::net
