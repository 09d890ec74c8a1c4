// G-code export: G0/G1 by the rapid flag, modal coordinates, decimals that keep every count, comments, errors;
// feed runs fitted with lines and arcs, tool changes.
#include "export/gcode.h"
#include "export/stream_csv.h"
#include "peripherals/setpoint_io.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <sstream>
#include <vector>

namespace vepro::output {
namespace {

std::string gcode(const std::string& csv, const output::GcodeOptions& options = {}) {
  std::istringstream in(csv);
  std::ostringstream out;
  output::write_gcode(in, out, options);
  return out.str();
}

output::GcodeOptions options(double counts_per_mm, double feed) {
  output::GcodeOptions o;
  o.counts_per_mm = counts_per_mm;
  o.feed_mm_per_min = feed;
  return o;
}

constexpr const char* kPreamble =
    "(VEPRO setpoint stream, 1000 counts/mm: G0 rapid, G1/G2/G3 cutting moves within 0.005 mm)\nG17 G21 G90 G91.1 G94\nF1000\n";

// A CSV stream of rows "x,y,z,plc,rapid" (t counts up, no events).
std::string stream_csv(const std::vector<std::array<std::int64_t, 5>>& rows) {
  std::string csv = "t,x,y,z,plc,rapid,event\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    csv += std::to_string(i);
    for (std::int64_t v : rows[i]) csv += ',' + std::to_string(v);
    csv += ",\n";
  }
  return csv;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(Gcode, RapidRowsAreG0CuttingRowsG1AndOnlyChangedAxesAreWritten) {
  const std::string out = gcode(
      "t,x,y,z,plc,rapid,event\n"
      "0,0,0,25000,0,0,\n"
      "1,1500,0,25000,0,1,\n"
      "2,1500,-2001,17500,0,1,\n"
      "3,1500,-2001,17500,0,0,\n"   // no motion: no line
      "4,1601,-2001,17500,0,0,\n"   // then back: two lines
      "5,-7,-2001,17500,0,0,\n");
  EXPECT_EQ(out, std::string(kPreamble) +
                     "G0 X0 Y0 Z25\n"  // the start of the stream: a positioning move even though rapid = 0
                     "G0 X1.5\n"
                     "G0 Y-2.001 Z17.5\n"
                     "G1 X1.601 F1000\n"
                     "G1 X-0.007 F1000\n"
                     "M2\n");
}

TEST(Gcode, PlcChangesAndEventsBecomeComments) {
  const std::string out = gcode(
      "t,x,y,plc,rapid,event\n"
      "0,0,0,0,0,\n"
      "1,10,0,7,0,3\n"
      "2,20,0,7,0,\n"
      "3,30,0,0,0,-4\n");
  EXPECT_EQ(out, std::string(kPreamble) + "G0 X0 Y0\n(PLC 7)\nS7 M4\nG1 X0.01 F1000\n(EVENT 3)\nG1 X0.02 F1000\n(PLC 0)\nM5\nG1 X0.03 F1000\n(EVENT -4)\nM2\n");
}

TEST(Gcode, DecimalsKeepEveryCount) {
  EXPECT_EQ(output::gcode_decimals(1000), 3);
  EXPECT_EQ(output::gcode_decimals(1), 0);
  EXPECT_EQ(output::gcode_decimals(10000), 4);
  EXPECT_EQ(output::gcode_decimals(2000), 5);  // 0.00001 mm = 0.02 count
  EXPECT_THROW(output::gcode_decimals(0.5), std::invalid_argument);
  const std::string out = gcode("x,y,rapid\n1,2,0\n3,2,0\n", options(2000, 500));
  EXPECT_NE(out.find("G0 X0.0005 Y0.001\nG1 X0.0015 F500\n"), std::string::npos) << out;
  EXPECT_NE(out.find("\nF500\n"), std::string::npos) << out;
}

int error_line(const std::string& csv) {
  try {
    gcode(csv);
  } catch (const StreamCsvError& e) {
    return static_cast<int>(e.line);
  }
  return 0;
}

TEST(Gcode, BadStreamsAreRefusedAtTheirLine) {
  EXPECT_EQ(error_line(""), 1);
  EXPECT_EQ(error_line("t,x,y,a,rapid\n0,1,2,3,0\n"), 1);  // an axis G-code export would drop
  EXPECT_EQ(error_line("t,x,rapid\n0,1,0\n"), 1);          // no y
  EXPECT_EQ(error_line("x,x,y,rapid\n"), 1);
  EXPECT_EQ(error_line("x,y,rapid\n"), 1);                 // no setpoints
  EXPECT_EQ(error_line("x,y,rapid\n1,2,0\n1,2\n"), 3);
  EXPECT_EQ(error_line("x,y,rapid\n1,2,0\n1,2.5,0\n"), 3);
  EXPECT_EQ(error_line("x,y,rapid\n1,2,2\n"), 2);
  EXPECT_EQ(error_line("x,y,rapid\n1,2147483648,0\n"), 2);  // beyond int32 counts
  std::istringstream in("x,y,rapid\n1,2,0\n");
  std::ostringstream out;
  EXPECT_THROW(output::write_gcode(in, out, options(1000, 0)), std::invalid_argument);
}

// With a clearance plane: G0 only for rapid moves wholly at or above it, a straight run of rapid rows is one
// G0 line, descents take the plunge feed, and the PLC word's tool and spindle become T M6 and S M3 (M5 at the end).
TEST(Gcode, SafeMotionWordsWithAClearancePlane) {
  output::GcodeOptions o;
  o.feed_mm_per_min = 900;
  o.plunge_feed_mm_per_min = 250;
  o.clearance_z = 2000;
  const std::uint32_t plc = (3u << 26) | (1u << 24) | 12000;  // tool 3, clockwise, 12000 rpm
  const std::string p = std::to_string(plc);
  const std::string out = gcode("t,x,y,z,plc,rapid,event\n"
                                "0,0,0,5000," + p + ",1,\n"
                                "1,1000,0,5000," + p + ",1,\n"     // on the way: merged
                                "2,2000,0,5000," + p + ",1,\n"
                                "3,2000,0,2000," + p + ",1,\n"
                                "4,2000,0,-1000," + p + ",1,\n"   // a rapid plunge below the plane: written as G1
                                "5,3000,0,-1000," + p + ",0,\n"
                                "6,3000,0,5000," + p + ",1,\n",   // a rapid retract from depth: G1 too
                                o);
  EXPECT_NE(out.find("T3 M6\nG43 H3\nS12000 M3\n"), std::string::npos) << out;
  EXPECT_NE(out.find("G0 X0 Y0 Z5\nG0 X2\nG0 Z2\nG1 Z-1 F250\nG1 X3 F900\nG1 Z5 F250\nM5\nM2\n"), std::string::npos) << out;
}

// A stream that starts below the clearance plane starts with a feed move to its first setpoint.
TEST(Gcode, AStreamStartingBelowTheClearancePlaneStartsWithAFeedMove) {
  output::GcodeOptions o;
  o.clearance_z = 2000;
  const std::string out = gcode(stream_csv({{0, 0, -1000, 0, 0}, {1000, 0, -1000, 0, 0}, {2000, 0, -1000, 0, 0}, {2000, 0, 5000, 0, 0}}), o);
  EXPECT_NE(out.find("F1000\nG1 X0 Y0 Z-1 F1000\nG1 X2 F1000\nG1 Z5 F1000\nM2\n"), std::string::npos) << out;
}

// A job writes its G-code from the stream in memory: the program must be the one `vepro gcode` makes of the
// stream's CSV, PLC words, events, rapid runs and the clearance plane included.
TEST(Gcode, TheStreamInMemoryGivesTheProgramOfItsCsv) {
  periph::SetpointBlock stream;
  stream.dim = 3;
  const std::uint32_t plc = (3u << 26) | (1u << 24) | 12000;
  auto add = [&](std::int32_t x, std::int32_t y, std::int32_t z, std::uint32_t word, bool rapid, std::optional<std::int32_t> event) {
    stream.axes.insert(stream.axes.end(), {x, y, z});
    stream.plc.push_back(word);
    stream.event.push_back(event.value_or(0));
    stream.flags.push_back(static_cast<std::uint8_t>((rapid ? periph::kRapid : 0) | (event ? periph::kEvent : 0)));
  };
  add(0, 0, 5000, 0, true, {});
  add(1000, 0, 5000, plc, true, {});
  add(2000, 0, 5000, plc, true, 0);  // an event of value 0 is still an event
  add(2000, 0, -1000, plc, true, {});
  add(2500, 700, -1000, plc, false, -4);
  add(2500, 700, -1000, plc, false, {});
  add(3000, 0, 5000, 0, true, {});
  std::ostringstream csv;
  periph::StreamWriter writer(csv, periph::StreamFormat::kCsv, 3);
  writer.write(stream);
  writer.finish();
  output::GcodeOptions o;
  o.plunge_feed_mm_per_min = 250;
  o.clearance_z = 2000;
  std::ostringstream from_memory;
  output::write_gcode(stream, from_memory, o);
  EXPECT_EQ(from_memory.str(), gcode(csv.str(), o));
  EXPECT_NE(from_memory.str().find("(EVENT 0)"), std::string::npos) << from_memory.str();
  periph::SetpointBlock empty;
  empty.dim = 3;
  EXPECT_THROW(write_gcode(empty, from_memory, o), std::invalid_argument);
}

// A feed run at one F is fitted: a straight edge is one G1, an arc one G2/G3 with I J from its start; rapids stay
// G0 and are never merged with feed moves; a descent (plunge feed) and a PLC change split runs.
TEST(Gcode, FeedRunsBecomeFewLinesAndArcs) {
  output::GcodeOptions o;
  o.plunge_feed_mm_per_min = 300;
  o.clearance_z = 2000;
  std::vector<std::array<std::int64_t, 5>> rows{{0, 0, 5000, 0, 1}, {0, 0, 2000, 0, 1}};
  for (int z = 1950; z >= -1000; z -= 50) rows.push_back({0, 0, z, 0, 0});          // a straight plunge
  for (int x = 50; x <= 20000; x += 50) rows.push_back({x, 0, -1000, 0, 0});        // a 20 mm edge
  for (int i = 1; i <= 300; ++i) {                                                  // a half circle, clockwise
    const double a = 3.141592653589793 * (1 - i / 300.0);
    rows.push_back({std::llround(30000 + 10000 * std::cos(a)), std::llround(10000 * std::sin(a)), -1000, 0, 0});
  }
  const std::uint32_t spindle = (1u << 24) | 9000;
  for (int x = 40050; x <= 42000; x += 50) rows.push_back({x, 0, -1000, x < 41000 ? 0 : spindle, 0});  // split at the PLC word
  rows.push_back({42000, 0, 5000, spindle, 1});
  rows.push_back({0, 0, 5000, spindle, 1});
  const std::string out = gcode(stream_csv(rows), o);
  EXPECT_NE(out.find("G0 X0 Y0 Z5\nG0 Z2\nG1 Z-1 F300\nG1 X20 F1000\nG2 X40 Y0 I10 J0 F1000\nG1 X40.95 F1000\n(PLC 16786216)\n"
                     "S9000 M3\nG1 X42 F1000\nG1 Z5 F300\nG0 X0\nM5\nM2\n"),
            std::string::npos)
      << out;
  o.tolerance_mm = 0;  // one G1 per setpoint
  EXPECT_EQ(count(gcode(stream_csv(rows), o), "G1 "), rows.size() - 3);
}

// Every tool change, however many, stops the spindle, changes the tool, takes its length offset and restarts
// the spindle, at the height the stream changes it (above the clearance plane).
TEST(Gcode, ToolChangesStopTheSpindleAndTakeTheToolsLengthOffset) {
  output::GcodeOptions o;
  o.clearance_z = 2000;
  const auto word = [](std::uint32_t tool, std::uint32_t rpm) { return std::int64_t((tool << 26) | (rpm ? 1u << 24 : 0) | rpm); };
  std::vector<std::array<std::int64_t, 5>> rows{{0, 0, 5000, word(1, 18000), 1}};
  const std::uint32_t tools[] = {1, 2, 3, 2, 5};
  for (std::size_t k = 0; k < std::size(tools); ++k) {
    const std::int64_t w = word(tools[k], 18000);
    rows.push_back({0, 0, 5000, w, 1});
    rows.push_back({0, 0, -500, w, 0});
    rows.push_back({std::int64_t(1000 * (k + 1)), 0, -500, w, 0});
    rows.push_back({std::int64_t(1000 * (k + 1)), 0, 5000, w, 0});
  }
  rows.push_back({0, 0, 5000, word(5, 0), 1});
  const std::string out = gcode(stream_csv(rows), o);
  EXPECT_EQ(count(out, " M6\n"), 5u) << out;
  EXPECT_EQ(count(out, "G43 H"), 5u) << out;
  EXPECT_NE(out.find("(PLC " + std::to_string(word(1, 18000)) + ")\nT1 M6\nG43 H1\nS18000 M3\nG0 X0 Y0 Z5\n"), std::string::npos) << out;
  for (std::uint32_t t : {2, 3, 5})
    EXPECT_NE(out.find("G1 Z5 F1000\n(PLC " + std::to_string(word(t, 18000)) + ")\nM5\nT" + std::to_string(t) + " M6\nG43 H" +
                       std::to_string(t) + "\nS18000 M3\n"),
              std::string::npos)
        << "tool " << t << ":\n" << out;
  EXPECT_NE(out.find("(PLC " + std::to_string(word(5, 0)) + ")\nM5\nG0 X0\nM2\n"), std::string::npos) << out;
  // A tool change below the clearance plane is refused at its row.
  rows.insert(rows.begin() + 3, {0, 0, -500, word(4, 18000), 0});
  EXPECT_EQ(error_line(stream_csv(rows)), 0) << "no clearance plane: nothing known about the height";
  try {
    gcode(stream_csv(rows), o);
    ADD_FAILURE() << "a tool change below the clearance plane was written";
  } catch (const StreamCsvError& e) {
    EXPECT_EQ(e.line, 5u);
    EXPECT_NE(std::string(e.what()).find("tool change to T4 below the clearance plane"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vepro::output
