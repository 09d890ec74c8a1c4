// DCU feedrate control: the one rule for replaying a setpoint stream at a feedrate, tick by tick on the ΔY10
// variable-rate interpolator (FeedInterpolator), and the whole stream at a constant feed (resample).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>

#include "dy10/stream.h"
#include "setpoint.h"

namespace vepro::periph {

inline constexpr int64_t kFeedMax = 1000;  // f_max: feedrates are per-mille of the programmed rate

// The point each servo tick reaches on a stream of setpoints under a feed that may change every tick, on
// dy10::Interpolator with f_max = kFeedMax. It works on setpoint indices only, so that any row layout can use it
// (periph::resample's SetpointBlock, the server's net::SetpointTable); the rows it describes follow these rules:
// - the first tick is the starting setpoint (the first one, or the last one when replaying from the end); every
//   later tick moves the phase by the feed of that tick, in kFeedMax-ths of a setpoint, so the axes take the
//   intermediate positions between the setpoints (rounded to the nearest count, halves upwards) and a negative
//   feed goes back along the path; the phase stops at the first and at the last setpoint, and feed 0 holds;
// - plc and the rapid flag come from move(), the setpoint whose arrival move the tick lies on (going back: the
//   move it is retracing; holding: the last tick's);
// - an event rides on the tick that reaches or passes its setpoint, reached(), in either direction, so retracing
//   a setpoint fires its event again; a held tick carries none.
// At feed +kFeedMax from the first setpoint the ticks are the setpoints themselves, at -kFeedMax from the last
// they are the setpoints in reverse.
class FeedInterpolator {
 public:
  // setpoints >= 1; throws std::invalid_argument otherwise.
  explicit FeedInterpolator(size_t setpoints, bool from_end = false);

  // Moves to the next tick's point at `feed` (|feed| <= kFeedMax, else dy10::Error).
  void tick(int64_t feed);

  // The setpoint at or before the point, and the one after it while the point lies between the two (else the same).
  size_t index() const { return index_; }
  size_t next_index() const { return fraction_ == 0 ? index_ : index_ + 1; }
  // An axis at the point from its values at index() and next_index().
  int64_t axis(int64_t here, int64_t next) const { return fraction_ == 0 ? here : phase_.interpolate(here, next); }
  size_t move() const { return move_; }
  // The setpoint whose event this tick carries if it has one. By reference: a copy is read back whole from the two
  // halves tick() just stored, which stalls store forwarding on every row.
  const std::optional<size_t>& reached() const { return reached_; }
  bool at_start() const { return phase_.at_start(); }
  bool at_end() const { return phase_.at_end(); }

 private:
  dy10::Interpolator phase_;
  // The phase's index and fraction, kept because the row accessors read them several times a tick and each
  // read of the phase is a division.
  size_t index_;
  int64_t fraction_;
  size_t move_;
  std::optional<size_t> reached_;
};

// The rows of a FeedInterpolator at the constant feed `feed` (-kFeedMax..kFeedMax, not 0), one per tick: from the
// first setpoint to the last, or for a negative feed from the last back to the first.
// Throws std::invalid_argument for a feed outside the range.
SetpointBlock resample(const SetpointBlock& stream, int64_t feed);

}  // namespace vepro::periph
