// What the server streams: a run's setpoint rows, the injected Runner that makes them, the feed interpolator
// that turns them into one setpoint per servo tick, and the CSV they are written as.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <vector>

#include "isa/expected.h"
#include "peripherals/feed.h"

namespace vepro::net {

inline constexpr int64_t kRapidFlag = 1;  // the move arriving at the setpoint is a rapid move
inline constexpr int64_t kEventFlag = 2;  // the event column holds an EVE value

// Rows of `width()` int64 values: t (the program's setpoint index), one value per axis, plc, flags, event.
struct SetpointTable {
  int axes = 3;
  std::vector<int64_t> values;

  size_t width() const { return static_cast<size_t>(axes) + 4; }
  size_t rows() const { return values.size() / width(); }
  std::span<const int64_t> row(size_t i) const { return std::span(values).subspan(i * width(), width()); }
  // Empty when well-formed, else why not (axes outside 1..15, a partial last row).
  std::optional<std::string> check() const;
};

// What bounds one run while it is computed. The runner checks both as it goes: `stop` of a run still being
// computed sets `cancel`, and a run whose table would outgrow `max_bytes` fails with a message naming the limit.
struct RunLimits {
  const std::atomic<bool>* cancel = nullptr;  // set: give up as soon as possible (the result is dropped)
  uint64_t max_bytes = 0;                     // the setpoint table's values, in bytes; 0 = unlimited
};

// Turns uploaded program bytes into setpoints; injected into the server (the VM in `vepro serve`).
class Runner {
 public:
  virtual ~Runner() = default;
  // At upload: empty when the image is acceptable, else where and why it is not.
  virtual std::optional<std::string> check(std::span<const std::byte> image) = 0;
  // Runs a checked image to its whole setpoint stream, or says why it could not (e.g. a VM fault, a limit).
  // Called on a worker thread, one run at a time.
  virtual Expected<SetpointTable, std::string> run(std::span<const std::byte> image, const RunLimits& limits) = 0;
};

// The setpoint of each servo tick from a run's setpoints under a live feed override: periph::FeedInterpolator
// (peripherals/feed.h, where the row rules are) over the table's rows, starting at the first setpoint, so a
// constant feed F > 0 gives exactly the stream `vepro run --feed F` writes. A run does not end when going back
// stops at the first setpoint (the axes hold there); it ends when the phase reaches the last one.
class FeedInterpolator {
 public:
  explicit FeedInterpolator(std::shared_ptr<const SetpointTable> table);

  // Writes the next tick's setpoint into `row` (width() values, t = sample()) and returns true, or returns
  // false once the last setpoint has been emitted. |feed_permille| <= kFeedMax.
  bool next(int32_t feed_permille, std::span<int64_t> row);
  // The next tick would repeat the current position: feed 0, or going back while at the first setpoint.
  bool holds(int32_t feed_permille) const;
  // The program setpoint at or before the last tick's point on the path.
  uint64_t sample() const { return point_ ? point_->index() : 0; }

 private:
  void put(std::span<int64_t> row) const;

  std::shared_ptr<const SetpointTable> table_;
  std::optional<periph::FeedInterpolator> point_;  // none for an empty table
  bool started_ = false;
};

// The setpoint CSV of `vepro run` (docs/reference/formats.md): header t,x,y,z,...,plc,rapid,event; t is the row's number in the
// stream (here its sequence number, so that a resumed file goes on where it stopped), event empty when none.
void write_csv_header(std::ostream& out, int axes);
void write_csv_rows(std::ostream& out, uint64_t first_sequence, std::span<const int64_t> values, size_t width);

}  // namespace vepro::net
