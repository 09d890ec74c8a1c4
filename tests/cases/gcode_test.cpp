// G-code export: G0/G1 by the rapid flag, modal coordinates, decimals that keep every count, comments, errors.
#include "cases/gcode.h"
#include "cases/stream_csv.h"

#include <gtest/gtest.h>

#include <sstream>

namespace vepro::cases {
namespace {

std::string gcode(const std::string& csv, const GcodeOptions& options = {}) {
  std::istringstream in(csv);
  std::ostringstream out;
  write_gcode(in, out, options);
  return out.str();
}

constexpr const char* kPreamble = "(VEPRO setpoint stream, 1000 counts/mm: G0 rapid, G1 cutting moves)\nG17 G21 G90 G94\nF1000\n";

TEST(Gcode, RapidRowsAreG0CuttingRowsG1AndOnlyChangedAxesAreWritten) {
  const std::string out = gcode(
      "t,x,y,z,plc,rapid,event\n"
      "0,0,0,25000,0,0,\n"
      "1,1500,0,25000,0,1,\n"
      "2,1500,-2001,17500,0,1,\n"
      "3,1500,-2001,17500,0,0,\n"   // no motion: no line
      "4,1501,-2001,17500,0,0,\n"
      "5,-7,-2001,17500,0,0,\n");
  EXPECT_EQ(out, std::string(kPreamble) +
                     "G0 X0 Y0 Z25\n"  // the start of the stream: a positioning move even though rapid = 0
                     "G0 X1.5\n"
                     "G0 Y-2.001 Z17.5\n"
                     "G1 X1.501\n"
                     "G1 X-0.007\n"
                     "M2\n");
}

TEST(Gcode, PlcChangesAndEventsBecomeComments) {
  const std::string out = gcode(
      "t,x,y,plc,rapid,event\n"
      "0,0,0,0,0,\n"
      "1,10,0,7,0,3\n"
      "2,20,0,7,0,\n"
      "3,30,0,0,0,-4\n");
  EXPECT_EQ(out, std::string(kPreamble) + "G0 X0 Y0\n(PLC 7)\nG1 X0.01\n(EVENT 3)\nG1 X0.02\n(PLC 0)\nG1 X0.03\n(EVENT -4)\nM2\n");
}

TEST(Gcode, DecimalsKeepEveryCount) {
  EXPECT_EQ(gcode_decimals(1000), 3);
  EXPECT_EQ(gcode_decimals(1), 0);
  EXPECT_EQ(gcode_decimals(10000), 4);
  EXPECT_EQ(gcode_decimals(2000), 5);  // 0.00001 mm = 0.02 count
  EXPECT_THROW(gcode_decimals(0.5), std::invalid_argument);
  const std::string out = gcode("x,y,rapid\n1,2,0\n3,2,0\n", {2000, 500});
  EXPECT_NE(out.find("G0 X0.0005 Y0.001\nG1 X0.0015\n"), std::string::npos) << out;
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
  EXPECT_THROW(write_gcode(in, out, {1000, 0}), std::invalid_argument);
}

}  // namespace
}  // namespace vepro::cases
