// Streaming ΔY10: a bidirectional, seekable cursor over one image and the variable-rate interpolator (4-4)/(4-5).
#pragma once

#include "dy10.h"
#include "image.h"

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace vepro::dy10 {

// Samples of one image, decoded a window at a time. The constructor validates the whole image once and keeps
// the decoder state every `interval` samples; any later access decodes at most one window from its checkpoint.
// The words must stay valid and unchanged while the cursor lives.
class Cursor {
 public:
  explicit Cursor(std::span<const uint32_t> words, uint32_t interval = 4096);

  uint32_t size() const { return layout_.samples; }
  int order() const { return layout_.order; }
  uint64_t words_used() const { return words_used_; }

  // Sample k (k < size()); throws Error otherwise.
  int64_t at(uint32_t k);

  // The position is a gap between samples, 0..size(): next() yields the sample after it and moves past it,
  // previous() the sample before it. Both return nullopt at the end they face.
  uint32_t position() const { return position_; }
  void seek(uint32_t position);
  std::optional<int64_t> next();
  std::optional<int64_t> previous();

 private:
  detail::Layout layout_;
  uint32_t interval_;
  std::vector<detail::State> checkpoints_;  // checkpoints_[w]: state before sample w * interval_
  std::vector<int64_t> window_;
  uint64_t window_index_ = ~uint64_t{0};   // which window window_ holds
  uint64_t words_used_ = 0;
  uint32_t position_ = 0;
};

// The phase of the variable-rate interpolator: a point between sample `index` and the next one, `fraction`
// f_max-ths of the way. One tick at feedrate f moves it by f / f_max samples, forwards or backwards, and stops
// it cleanly at the first and last sample. Integer arithmetic throughout.
class Interpolator {
 public:
  // samples >= 1, f_max in 1..2^31-1; throws Error otherwise or when the phase range would not fit int64.
  Interpolator(uint64_t samples, int64_t f_max);

  // |f| <= f_max; throws Error otherwise.
  void tick(int64_t f);
  void seek(uint64_t sample);

  uint64_t index() const { return static_cast<uint64_t>(phase_ / f_max_); }
  int64_t fraction() const { return phase_ % f_max_; }
  int64_t f_max() const { return f_max_; }
  bool at_start() const { return phase_ == 0; }
  bool at_end() const { return phase_ == last_; }

  // u_i + (u_{i+1} - u_i) * fraction / f_max, rounded to the nearest count (halves upwards); `next` is unused
  // when fraction() is 0, so it may be anything at the last sample.
  int64_t interpolate(int64_t current, int64_t next) const;

 private:
  int64_t f_max_;
  int64_t last_;       // (samples - 1) * f_max
  int64_t phase_ = 0;  // index * f_max + fraction
};

// One axis driven like the DCU drives it: a cursor under an interpolator, one setpoint per tick.
struct Setpoint {
  int64_t position = 0;
  int64_t velocity = 0;      // position - previous position: counts per tick
  int64_t acceleration = 0;  // velocity - previous velocity
};

class Feeder {
 public:
  Feeder(Cursor& cursor, int64_t f_max);

  Setpoint tick(int64_t f);
  const Setpoint& current() const { return current_; }
  const Interpolator& phase() const { return phase_; }

 private:
  int64_t position_now();

  Cursor& cursor_;
  Interpolator phase_;
  Setpoint current_;
  uint64_t segment_ = ~uint64_t{0};  // index whose samples segment_start_/segment_end_ hold
  int64_t segment_start_ = 0;
  int64_t segment_end_ = 0;
};

}  // namespace vepro::dy10
