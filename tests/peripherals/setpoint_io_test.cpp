// The stream files: CSV header and rows, halstreamer lines and cfg, binary header and row layout.
#include "peripherals/setpoint_io.h"

#include <gtest/gtest.h>

#include <sstream>

using namespace vepro::periph;

namespace {
SetpointBlock two_rows() {
  SetpointBlock b;
  b.dim = 3;
  b.axes = {1, -2, 3, 4, 5, 6};
  b.plc = {385895968u, 0};
  b.event = {0, -7};
  b.flags = {kRapid, kEvent};
  return b;
}
}  // namespace

TEST(SetpointIo, Csv) {
  std::ostringstream out;
  StreamWriter w(out, StreamFormat::kCsv, 3);
  w.write(two_rows());
  w.finish();
  EXPECT_EQ(out.str(), "t,x,y,z,plc,rapid,event\n0,1,-2,3,385895968,1,\n1,4,5,6,0,0,-7\n");
}

TEST(SetpointIo, HalStreamer) {
  std::ostringstream out;
  StreamWriter w(out, StreamFormat::kHal, 3);
  w.write(two_rows());
  w.finish();
  EXPECT_EQ(out.str(), "1 -2 3 385895968 1 0\n4 5 6 0 0 -7\n");
  EXPECT_EQ(hal_config(3), "fffubs");
}

TEST(SetpointIo, BinaryHeaderCountsTheRows) {
  std::stringstream out;
  StreamWriter w(out, StreamFormat::kBin, 3);
  w.write(two_rows());
  w.write(two_rows());
  w.finish();
  std::string s = out.str();
  ASSERT_EQ(s.size(), 20u + 4 * (4 * 3 + 9));
  EXPECT_EQ(s.substr(0, 4), "VSPT");
  EXPECT_EQ(static_cast<uint8_t>(s[12]), 4);  // u64 row count, little-endian
  EXPECT_EQ(static_cast<uint8_t>(s[20 + 4]), 0xFE);  // row 0, y = -2
  EXPECT_EQ(static_cast<uint8_t>(s[20 + 20]), kRapid);  // row 0's flags after axes, plc, event
  EXPECT_THROW(parse_stream_format("json"), std::invalid_argument);
}

TEST(SetpointIo, WideAxisNames) {
  std::ostringstream out;
  StreamWriter w(out, StreamFormat::kCsv, 11);
  EXPECT_EQ(out.str(), "t,x,y,z,a,b,c,u,v,w,axis10,axis11,plc,rapid,event\n");
}
