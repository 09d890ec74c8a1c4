// What the server streams: a run's setpoint rows, the injected Runner that makes them, the feed control that
// turns them into one setpoint per servo tick, and the CSV they are written as.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <vector>

#include "isa/expected.h"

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

// Turns uploaded program bytes into setpoints; injected into the server (the VM in `vepro serve`).
class Runner {
 public:
  virtual ~Runner() = default;
  // At upload: empty when the image is acceptable, else where and why it is not.
  virtual std::optional<std::string> check(std::span<const std::byte> image) = 0;
  // Runs a checked image to its whole setpoint stream, or says why it could not (e.g. a VM fault). Called on a
  // worker thread, one run at a time.
  virtual Expected<SetpointTable, std::string> run(std::span<const std::byte> image) = 0;
};

// Produces the setpoint of each servo tick from a run's setpoints under a live feed override (per-mille of
// f_max, negative = backwards along the path). The interface lets the ΔY10 variable-rate interpolator replace
// the sample-index rate below.
class FeedControl {
 public:
  virtual ~FeedControl() = default;
  // Writes the next tick's setpoint into `row` (width() values) and returns true, or returns false once the
  // path has been run past its last setpoint.
  virtual bool next(int32_t feed_permille, std::span<int64_t> row) = 0;
  // Index of the program setpoint the last tick came from.
  virtual uint64_t sample() const = 0;
};

// The feed as a rate on the sample index: a position in thousandths of a sample advances by the feed each tick
// and the tick emits the program setpoint under it. At +f_max the output is the program's stream exactly; at
// a lower feed setpoints repeat (the axes hold between them); going backwards stops at the first setpoint.
class SampleRateFeed : public FeedControl {
 public:
  explicit SampleRateFeed(std::shared_ptr<const SetpointTable> table) : table_(std::move(table)) {}
  bool next(int32_t feed_permille, std::span<int64_t> row) override;
  uint64_t sample() const override { return sample_; }

 private:
  std::shared_ptr<const SetpointTable> table_;
  int64_t position_ = 0;  // in 1/1000 samples
  uint64_t sample_ = 0;
};

// The setpoint CSV of `vepro run` (docs/vm.md): header t,x,y,z,...,plc,rapid,event; t is the row's number in the
// stream (here its sequence number, so that a resumed file goes on where it stopped), event empty when none.
void write_csv_header(std::ostream& out, int axes);
void write_csv_rows(std::ostream& out, uint64_t first_sequence, std::span<const int64_t> values, size_t width);

}  // namespace vepro::net
