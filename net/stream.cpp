// The setpoint table check, the sample-rate feed control and the setpoint CSV.
#include "net/stream.h"

#include "net/messages.h"
#include "peripherals/curve.h"

#include <algorithm>

namespace vepro::net {

std::optional<std::string> SetpointTable::check() const {
  if (axes < 1 || axes > kMaxAxes) return "axis count " + std::to_string(axes) + " outside 1.." + std::to_string(kMaxAxes);
  if (values.size() % width() != 0) {
    return std::to_string(values.size()) + " values are not whole rows of " + std::to_string(width());
  }
  return std::nullopt;
}

bool SampleRateFeed::next(int32_t feed_permille, std::span<int64_t> row) {
  const auto rows = static_cast<int64_t>(table_->rows());
  if (position_ >= rows * kFeedMax) return false;
  sample_ = static_cast<uint64_t>(position_ / kFeedMax);
  const auto source = table_->row(sample_);
  std::copy(source.begin(), source.end(), row.begin());
  position_ = std::max<int64_t>(0, position_ + feed_permille);
  return true;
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
