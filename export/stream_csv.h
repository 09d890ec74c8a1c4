// Reading setpoint stream CSVs (header t,x,y,z,...,plc,rapid) for plotting.
#pragma once

#include <cstddef>
#include <cstdint>
#include <istream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace vepro::output {

struct StreamPoint {
  float x = 0, y = 0, z = 0;  // counts; float is exact up to 2^24 counts (16.7 m at 1 µm)
  bool rapid = false;         // the move that ends at this setpoint is a rapid move
  std::uint32_t plc = 0;      // the PLC word (0 when the file has no plc column)
};

// Bad stream CSV at a 1-based line.
struct StreamCsvError : std::runtime_error {
  StreamCsvError(std::size_t line, const std::string& what) : std::runtime_error(what), line(line) {}
  std::size_t line;
};

// Columns are found by name in the header: x, y and rapid are required, z and plc are optional (0 when absent),
// others (t, event, further axes) are ignored. Every row must have as many fields as the header.
std::vector<StreamPoint> read_stream_csv(std::istream& in);

// The fields of one CSV row (no quoting in these files), a trailing CR removed.
std::vector<std::string_view> split_csv_row(std::string_view line);

}  // namespace vepro::output
