// The setpoint table check, the feed interpolator's rows in the table layout and the setpoint CSV.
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
  if (table_->rows() > 0) point_.emplace(table_->rows());
}

void FeedInterpolator::release() {
  released_sample_ = sample();
  point_.reset();
  table_.reset();
}

bool FeedInterpolator::holds(int32_t feed_permille) const {
  return started_ && point_ && (feed_permille == 0 || (feed_permille < 0 && point_->at_start()));
}

bool FeedInterpolator::next(int32_t feed_permille, std::span<int64_t> row) {
  if (!point_) return false;
  if (started_) {
    if (point_->at_end()) return false;
    point_->tick(feed_permille);
  }
  started_ = true;
  put(row);
  return true;
}

void FeedInterpolator::put(std::span<int64_t> row) const {
  const size_t axes = static_cast<size_t>(table_->axes);
  const auto here = table_->row(point_->index());
  const auto next = table_->row(point_->next_index());
  row[0] = static_cast<int64_t>(point_->index());
  for (size_t a = 1; a <= axes; ++a) row[a] = point_->axis(here[a], next[a]);
  const auto move = table_->row(point_->move());
  row[axes + 1] = move[axes + 1];
  const auto& reached = point_->reached();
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
