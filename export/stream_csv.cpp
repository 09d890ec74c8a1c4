// Setpoint stream CSV reader: header lookup by column name, strict numeric fields, errors by line.
#include "stream_csv.h"

#include <charconv>
#include <cmath>
#include <string_view>

namespace vepro::output {
std::vector<std::string_view> split_csv_row(std::string_view line) {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    fields.push_back(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) return fields;
    start = comma + 1;
  }
}

std::vector<StreamPoint> read_stream_csv(std::istream& in) {
  std::string line;
  if (!std::getline(in, line)) throw StreamCsvError(1, "empty file: expected a header t,x,y,z,...,plc,rapid");
  const auto header_views = split_csv_row(line);
  const std::vector<std::string> header(header_views.begin(), header_views.end());  // `line` is reused below
  const auto column = [&](std::string_view name, bool required) -> std::ptrdiff_t {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<std::ptrdiff_t>(i);
    if (required) throw StreamCsvError(1, "header has no '" + std::string(name) + "' column");
    return -1;
  };
  const std::ptrdiff_t cx = column("x", true), cy = column("y", true), cz = column("z", false),
                       crapid = column("rapid", true), cplc = column("plc", false);
  std::vector<StreamPoint> points;
  std::size_t number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line == "\r") continue;
    const auto fields = split_csv_row(line);
    if (fields.size() != header.size())
      throw StreamCsvError(number, "expected " + std::to_string(header.size()) + " fields, found " +
                                       std::to_string(fields.size()));
    const auto value = [&](std::ptrdiff_t c) {
      const std::string_view f = fields[static_cast<std::size_t>(c)];
      double v = 0;
      const auto r = std::from_chars(f.data(), f.data() + f.size(), v);
      if (r.ec != std::errc() || r.ptr != f.data() + f.size() || !std::isfinite(v))
        throw StreamCsvError(number, "column " + header[static_cast<std::size_t>(c)] + ": '" +
                                         std::string(f) + "' is not a number");
      return v;
    };
    const double rapid = value(crapid);
    if (rapid != 0 && rapid != 1) throw StreamCsvError(number, "column rapid must be 0 or 1");
    const double plc = cplc >= 0 ? value(cplc) : 0;
    if (plc < 0 || plc > 4294967295.0 || plc != std::floor(plc))
      throw StreamCsvError(number, "column plc must be an unsigned 32-bit integer");
    points.push_back({static_cast<float>(value(cx)), static_cast<float>(value(cy)),
                      cz >= 0 ? static_cast<float>(value(cz)) : 0.0f, rapid == 1, static_cast<std::uint32_t>(plc)});
  }
  return points;
}

}  // namespace vepro::output
