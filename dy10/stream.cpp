// Streaming ΔY10: checkpointed windows for forward/backward/seek access and the integer interpolator.
#include "stream.h"

#include <fmt/format.h>

#include <algorithm>

namespace vepro::dy10 {

__extension__ typedef __int128 Wide;  // the interpolation product needs 96 bits

Cursor::Cursor(std::span<const uint32_t> words, uint32_t interval)
    : layout_(detail::parse_header(words)), interval_(interval) {
  if (interval_ == 0) throw Error("cursor: the checkpoint interval must be at least 1");
  window_.resize(std::min(interval_, layout_.samples));
  detail::State state;
  while (state.sample < layout_.samples) {
    checkpoints_.push_back(state);
    const uint32_t count = std::min(interval_, layout_.samples - state.sample);
    detail::decode_samples(layout_, state, window_.data(), count);
  }
  words_used_ = detail::finish(layout_, state);
}

int64_t Cursor::at(uint32_t k) {
  if (k >= layout_.samples) throw Error(fmt::format("cursor: sample {} is past the {} samples", k, layout_.samples));
  const uint64_t window = k / interval_;
  if (window != window_index_) {
    detail::State state = checkpoints_[window];
    const uint32_t count = std::min(interval_, layout_.samples - state.sample);
    detail::decode_samples(layout_, state, window_.data(), count);
    window_index_ = window;
  }
  return window_[k % interval_];
}

void Cursor::seek(uint32_t position) {
  if (position > layout_.samples)
    throw Error(fmt::format("cursor: position {} is past the {} samples", position, layout_.samples));
  position_ = position;
}

std::optional<int64_t> Cursor::next() {
  if (position_ == layout_.samples) return std::nullopt;
  return at(position_++);
}

std::optional<int64_t> Cursor::previous() {
  if (position_ == 0) return std::nullopt;
  return at(--position_);
}

Interpolator::Interpolator(uint64_t samples, int64_t f_max) : f_max_(f_max) {
  if (samples == 0) throw Error("interpolator: there are no samples to move along");
  if (f_max < 1 || f_max > INT32_MAX)
    throw Error(fmt::format("interpolator: f_max = {} is outside 1..2^31-1", f_max));
  // samples * f_max must fit, so that phase + f stays inside int64 before the clamp.
  int64_t beyond_last = 0;
  if (samples > static_cast<uint64_t>(INT64_MAX) ||
      __builtin_mul_overflow(static_cast<int64_t>(samples), f_max, &beyond_last))
    throw Error(fmt::format("interpolator: {} samples at f_max = {} overflow the 64-bit phase", samples, f_max));
  last_ = beyond_last - f_max;
}

void Interpolator::tick(int64_t f) {
  if (f < -f_max_ || f > f_max_)
    throw Error(fmt::format("interpolator: feedrate {} is outside [-{}, {}]", f, f_max_, f_max_));
  phase_ = std::clamp(phase_ + f, int64_t{0}, last_);
}

void Interpolator::seek(uint64_t sample) {
  if (sample > static_cast<uint64_t>(last_ / f_max_))
    throw Error(fmt::format("interpolator: sample {} is past the last sample {}", sample, last_ / f_max_));
  phase_ = static_cast<int64_t>(sample) * f_max_;
}

int64_t Interpolator::interpolate(int64_t current, int64_t next) const {
  const int64_t r = fraction();
  if (r == 0) return current;
  // floor((2 du r + f_max) / (2 f_max)) in Wide: du spans up to 2^64, r < f_max < 2^31.
  const Wide numerator = 2 * (static_cast<Wide>(next) - current) * r + f_max_;
  const Wide denominator = 2 * static_cast<Wide>(f_max_);
  Wide step = numerator / denominator;
  if (numerator % denominator != 0 && numerator < 0) --step;
  return static_cast<int64_t>(current + step);
}

Feeder::Feeder(Cursor& cursor, int64_t f_max) : cursor_(cursor), phase_(cursor.size(), f_max) {
  current_.position = position_now();
}

int64_t Feeder::position_now() {
  const uint64_t i = phase_.index();
  // The two samples around the phase are kept, so a phase near a window edge does not decode windows in turn.
  if (i != segment_) {
    segment_ = i;
    segment_start_ = cursor_.at(static_cast<uint32_t>(i));
    segment_end_ = i + 1 < cursor_.size() ? cursor_.at(static_cast<uint32_t>(i + 1)) : segment_start_;
  }
  return phase_.interpolate(segment_start_, segment_end_);
}

Setpoint Feeder::tick(int64_t f) {
  phase_.tick(f);
  Setpoint next;
  next.position = position_now();
  if (__builtin_sub_overflow(next.position, current_.position, &next.velocity) ||
      __builtin_sub_overflow(next.velocity, current_.velocity, &next.acceleration))
    throw Error(fmt::format("feeder: the velocity or acceleration at phase {}+{}/{} overflows int64",
                            phase_.index(), phase_.fraction(), phase_.f_max()));
  current_ = next;
  return current_;
}

}  // namespace vepro::dy10
