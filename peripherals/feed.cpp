// The feed rule on dy10::Interpolator (no second interpolator is written here) and its constant-feed replay.
#include "feed.h"

#include <stdexcept>
#include <string>

namespace vepro::periph {

namespace {
dy10::Interpolator start_phase(size_t setpoints, bool from_end) {
  if (setpoints == 0) throw std::invalid_argument("feed interpolator: the stream has no setpoints");
  dy10::Interpolator phase(setpoints, kFeedMax);
  if (from_end) phase.seek(setpoints - 1);
  return phase;
}
}  // namespace

FeedInterpolator::FeedInterpolator(size_t setpoints, bool from_end)
    : phase_(start_phase(setpoints, from_end)), index_(phase_.index()), fraction_(phase_.fraction()),
      move_(index_), reached_(index_) {}

void FeedInterpolator::tick(int64_t feed) {
  const int64_t before = static_cast<int64_t>(index_) * kFeedMax + fraction_;
  phase_.tick(feed);
  index_ = phase_.index();
  fraction_ = phase_.fraction();
  const int64_t after = static_cast<int64_t>(index_) * kFeedMax + fraction_;
  const size_t i = index_;
  const bool on_sample = fraction_ == 0;
  reached_.reset();
  // |feed| <= f_max, so a tick reaches at most one setpoint: the one in (before, after] going forwards, in
  // [after, before) going back. A tick that does not move keeps the move.
  if (after > before) {
    move_ = on_sample ? i : i + 1;
    if (static_cast<int64_t>(i) * kFeedMax > before) reached_ = i;
  } else if (after < before) {
    move_ = i + 1;
    const size_t ahead = on_sample ? i : i + 1;  // the first setpoint at or after `after`
    if (static_cast<int64_t>(ahead) * kFeedMax < before) reached_ = ahead;
  }
}

SetpointBlock resample(const SetpointBlock& in, int64_t feed) {
  if (feed == 0 || feed < -kFeedMax || feed > kFeedMax)
    throw std::invalid_argument("feed " + std::to_string(feed) + " per-mille is outside -1000..1000 or zero");
  SetpointBlock out;
  out.dim = in.dim;
  if (in.size() == 0) return out;
  const bool backwards = feed < 0;
  const size_t dim = static_cast<size_t>(in.dim);
  FeedInterpolator point(in.size(), backwards);
  for (;;) {
    const int32_t* here = in.axes.data() + point.index() * dim;
    const int32_t* next = in.axes.data() + point.next_index() * dim;
    for (size_t k = 0; k < dim; ++k) out.axes.push_back(static_cast<int32_t>(point.axis(here[k], next[k])));
    const size_t move = point.move();
    out.plc.push_back(in.plc[move]);
    uint8_t flags = in.flags[move] & kRapid;
    int32_t event = 0;
    const auto& reached = point.reached();
    if (reached && (in.flags[*reached] & kEvent)) flags |= kEvent, event = in.event[*reached];
    out.flags.push_back(flags);
    out.event.push_back(event);
    if (backwards ? point.at_start() : point.at_end()) break;
    point.tick(feed);
  }
  return out;
}

}  // namespace vepro::periph
