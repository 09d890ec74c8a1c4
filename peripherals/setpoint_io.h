// Setpoint stream files: CSV, LinuxCNC halstreamer text and the packed binary format (docs/reference/formats.md).
#pragma once

#include <cstdint>
#include <ostream>
#include <string>

#include "setpoint.h"

namespace vepro::periph {

enum class StreamFormat { kCsv, kHal, kBin };

// Parses "csv", "hal" or "bin"; throws std::invalid_argument otherwise.
StreamFormat parse_stream_format(const std::string& name);

// The halstreamer cfg string for `loadrt streamer cfg=...`: one f per axis, u for the PLC word, b for
// rapid, s for the event.
std::string hal_config(int dim);

// Writes a stream to an ostream as it arrives. The binary format's row count is patched into its header
// by finish(), so binary output needs a seekable stream.
class StreamWriter : public SetpointSink {
 public:
  StreamWriter(std::ostream& out, StreamFormat format, int dim);
  void write(const SetpointBlock& block) override;
  // Completes the file; throws std::runtime_error when the stream failed.
  void finish();
  uint64_t rows() const { return rows_; }

 private:
  std::ostream& out_;
  StreamFormat format_;
  int dim_;
  uint64_t rows_ = 0;
  std::streampos count_at_{};
};

inline constexpr char kBinMagic[4] = {'V', 'S', 'P', 'T'};
inline constexpr uint32_t kBinVersion = 1;

}  // namespace vepro::periph
