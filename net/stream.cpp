// The setpoint table check, the sample-rate feed control and the setpoint CSV.
#include "net/stream.h"

#include "net/messages.h"
#include "net/protocol.h"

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
  static constexpr const char* kAxisNames[kMaxAxes] = {"x", "y", "z", "a", "b", "c", "u", "v", "w"};
  out << 't';
  for (int a = 0; a < axes; ++a) out << ',' << kAxisNames[a];
  out << ",plc,rapid\n";
}

void write_csv_rows(std::ostream& out, std::span<const int64_t> values, size_t width) {
  for (size_t i = 0; i < values.size(); ++i) out << values[i] << ((i + 1) % width ? ',' : '\n');
}

}  // namespace vepro::net
