// The DCU's output: setpoints in columnar blocks, and the sink interface they are written to.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace vepro::periph {

// Row flags.
inline constexpr uint8_t kRapid = 1;  // the move arriving at this setpoint is a rapid (non-cutting) move
inline constexpr uint8_t kEvent = 2;  // an EVE value is attached to this setpoint

// Rows of setpoints; row i's axes are axes[i*dim .. i*dim+dim-1] (axis 1 first).
struct SetpointBlock {
  int dim = 0;
  std::vector<int32_t> axes;
  std::vector<uint32_t> plc;    // P at this setpoint
  std::vector<int32_t> event;   // the EVE value when flags has kEvent, else 0
  std::vector<uint8_t> flags;

  size_t size() const { return plc.size(); }
  std::span<const int32_t> row(size_t i) const { return std::span<const int32_t>(axes).subspan(i * dim, dim); }
  bool rapid(size_t i) const { return flags[i] & kRapid; }
  void clear() { axes.clear(), plc.clear(), event.clear(), flags.clear(); }
  void append(const SetpointBlock& more);
  friend bool operator==(const SetpointBlock&, const SetpointBlock&) = default;
};

class SetpointSink {
 public:
  virtual ~SetpointSink() = default;
  // Called with consecutive blocks of the stream; the block is reused after the call returns.
  virtual void write(const SetpointBlock& block) = 0;
};

// Keeps the whole stream in memory (tests, feed resampling, benchmarks).
class MemorySink : public SetpointSink {
 public:
  explicit MemorySink(int dim) { stream.dim = dim; }
  void write(const SetpointBlock& block) override { stream.append(block); }
  SetpointBlock stream;
};

}  // namespace vepro::periph
