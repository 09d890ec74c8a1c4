// The safe-motion check of a setpoint stream: rapids above the clearance plane, safe start and end, no gouge.
#include "check.h"

#include "cases/stream_csv.h"
#include "peripherals/plc.h"

#include <charconv>
#include <cmath>
#include <sstream>

namespace vepro::jobs {
namespace {

constexpr std::size_t kMaxListed = 20;
constexpr double kWallTolerance = 10;  // counts (µm)
constexpr double kCheckReach = 2000;   // counts beyond the tool radius a wall query looks (µm): the disc it answers for

}  // namespace

std::vector<Setpoint> read_setpoints(std::istream& in) {
  using cases::StreamCsvError;
  using cases::split_csv_row;
  std::string line;
  if (!std::getline(in, line)) throw StreamCsvError(1, "empty file: expected a header t,x,y,z,...,rapid");
  const auto names = split_csv_row(line);
  std::ptrdiff_t col[4] = {-1, -1, -1, -1};  // x y z rapid
  static constexpr const char* kNames[4] = {"x", "y", "z", "rapid"};
  std::ptrdiff_t plc = -1;
  for (std::size_t i = 0; i < names.size(); ++i) {
    for (int k = 0; k < 4; ++k)
      if (names[i] == kNames[k]) col[k] = static_cast<std::ptrdiff_t>(i);
    if (names[i] == "plc") plc = static_cast<std::ptrdiff_t>(i);
  }
  for (int k = 0; k < 4; ++k)
    if (col[k] < 0) throw StreamCsvError(1, std::string("header has no '") + kNames[k] + "' column");
  std::vector<Setpoint> rows;
  for (std::size_t number = 2; std::getline(in, line); ++number) {
    if (line.empty() || line == "\r") continue;
    const auto fields = split_csv_row(line);
    if (fields.size() != names.size())
      throw StreamCsvError(number, "expected " + std::to_string(names.size()) + " fields, found " + std::to_string(fields.size()));
    std::int32_t v[4];
    for (int k = 0; k < 4; ++k) {
      const std::string_view f = fields[static_cast<std::size_t>(col[k])];
      const auto r = std::from_chars(f.data(), f.data() + f.size(), v[k]);
      if (r.ec != std::errc() || r.ptr != f.data() + f.size() || (k == 3 && v[k] != 0 && v[k] != 1))
        throw StreamCsvError(number, std::string("column ") + kNames[k] + ": '" + std::string(f) + "' is not " +
                                         (k == 3 ? "0 or 1" : "a 32-bit integer"));
    }
    std::uint32_t word = 0;
    if (plc >= 0) {
      const std::string_view f = fields[static_cast<std::size_t>(plc)];
      const auto r = std::from_chars(f.data(), f.data() + f.size(), word);
      if (r.ec != std::errc() || r.ptr != f.data() + f.size())
        throw StreamCsvError(number, "column plc: '" + std::string(f) + "' is not a 32-bit PLC word");
    }
    rows.push_back({v[0], v[1], v[2], v[3] == 1, periph::decode_plc(word).tool});
  }
  return rows;
}

CheckReport check_stream(std::span<const Setpoint> s, const CheckOptions& o) {
  CheckReport report;
  report.setpoints = s.size();
  const double cpm = o.counts_per_mm;
  auto violation = [&](std::size_t row, const std::string& what) {
    if (report.violations.size() < kMaxListed) report.violations.push_back("row " + std::to_string(row + 1) + ": " + what);
    ++report.violation_count;
  };
  auto mm = [&](double counts) {
    std::ostringstream t;
    t.precision(6);
    t << counts / cpm << " mm";
    return t.str();
  };
  if (s.empty()) {
    violation(0, "the stream has no setpoints");
    return report;
  }
  const double clear = std::round((o.stock_top + o.clearance) * cpm), top = std::round(o.stock_top * cpm);
  const double safe = std::isnan(o.safe_z) ? clear : std::round(o.safe_z * cpm);
  if (s.front().z < safe) violation(0, "the stream starts at Z " + mm(s.front().z) + ", below the safe height " + mm(safe));
  if (s.back().z < safe) violation(s.size() - 1, "the stream ends at Z " + mm(s.back().z) + ", below the safe height " + mm(safe));
  if (s.front().rapid && s.front().z < clear) violation(0, "a rapid move below the clearance plane " + mm(clear));
  // The radius of the tool in the spindle at a row.
  auto radius_of = [&](std::uint32_t tool) {
    for (const auto& [number, diameter] : o.tool_diameters)
      if (number == tool) return diameter / 2 * cpm;
    return o.tool_diameter / 2 * cpm;
  };
  double radius = radius_of(s.front().tool);
  const bool walls = o.walls && !o.walls->empty() && (radius > 0 || !o.tool_diameters.empty());
  double slack = 0, anchor_x = 0, anchor_y = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Setpoint& b = s[i];
    if (i > 0) {
      const Setpoint& a = s[i - 1];
      const double length = std::sqrt(std::pow(double(b.x) - a.x, 2) + std::pow(double(b.y) - a.y, 2) + std::pow(double(b.z) - a.z, 2));
      (b.rapid ? report.rapid_mm : report.cutting_mm) += length / cpm;
      if (a.z < clear && b.z >= clear) ++report.retracts;
      if (a.z >= clear && b.z < clear) ++report.entries;
      if (b.rapid && (a.z < clear || b.z < clear))
        violation(i, "a rapid move below the clearance plane " + mm(clear) + " (Z " + mm(a.z) + " to " + mm(b.z) + ")");
      if (!b.rapid && a.z > clear && b.z > clear && length > 0)
        violation(i, "a move above the clearance plane flagged as cutting (Z " + mm(b.z) + ")");
    }
    if (i > 0 && b.tool != s[i - 1].tool) radius = radius_of(b.tool), slack = 0;
    if (walls && !b.rapid && b.z < top && radius > 0) {
      // A wall query answers for a disc: a point within `slack` of the last one queried is as far inside and
      // no nearer to a wall than the tool radius allows (its clearance is at least the queried one less the
      // distance), so most setpoints of a pass need no query of their own.
      const double dx = double(b.x) - anchor_x, dy = double(b.y) - anchor_y;
      if (slack > 0 && dx * dx + dy * dy < slack * slack) continue;
      slack = 0;
      const double allowed = radius - kWallTolerance;
      const double clearance = o.walls->clearance(b.x, b.y, allowed + kCheckReach);
      if (!o.walls->inside(b.x, b.y))
        violation(i, "a cut outside the pocket at (" + mm(b.x) + ", " + mm(b.y) + ")");
      else if (clearance < allowed)
        violation(i, "a gouge: the tool centre at (" + mm(b.x) + ", " + mm(b.y) + ") is nearer than the tool radius to a wall");
      else
        slack = clearance - allowed, anchor_x = b.x, anchor_y = b.y;
    }
  }
  return report;
}

std::string describe(const CheckReport& r) {
  std::ostringstream t;
  t.setf(std::ios::fixed);
  t.precision(1);
  t << r.setpoints << " setpoints: cutting " << r.cutting_mm << " mm, rapid " << r.rapid_mm << " mm, " << r.retracts
    << " retracts, " << r.entries << " entries";
  return t.str();
}

}  // namespace vepro::jobs
