// The size table after thesis Table 5-10: base curves, their ΔY10 size, the stream, and the image-to-stream ratio.
#pragma once

#include <cstdint>
#include <istream>
#include <optional>
#include <string>
#include <vector>

namespace vepro::output {

struct SizeRow {
  std::string name;
  std::uint64_t base_commands = 0;           // points in all base curves
  std::uint64_t base_bytes = 0;              // original (uncompressed) base curve size
  std::uint64_t compressed_base_bytes = 0;   // the base curves' ΔY10 images
  std::uint64_t stream_commands = 0;         // setpoints in the tool trajectory
  std::uint64_t stream_bytes = 0;            // its raw size
  std::optional<std::uint64_t> image_bytes;  // whole VEPRO image (program + compressed data), when known
  std::optional<std::uint64_t> zstd_bytes;   // the raw stream compressed by zstd -19, when known
};

// Image size over raw stream size: image_bytes when given, else the compressed base curves (thesis eq. 5-1).
double image_to_stream_ratio(const SizeRow& row);

// Rows = the quantities, one column per case, thousands separated; the ratio in percent.
std::string format_size_table(const std::vector<SizeRow>& rows);

// CSV with header case,base_commands,base_bytes,compressed_bytes,stream_commands,stream_bytes followed by any
// of the optional columns image_bytes, zstd_bytes; throws std::runtime_error("line N: ...") on a malformed row.
std::vector<SizeRow> read_size_rows(std::istream& in);

}  // namespace vepro::output
