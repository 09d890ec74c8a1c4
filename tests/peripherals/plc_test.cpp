// The PLC word of §5.4.1: the thesis' example and the field limits.
#include "peripherals/plc.h"

#include <gtest/gtest.h>

using namespace vepro::periph;

TEST(Plc, ThesisExampleDecodes) {
  PlcState s = decode_plc(385895968u);
  EXPECT_EQ(s.spindle_rpm, 20000u);
  EXPECT_TRUE(s.clockwise);
  EXPECT_TRUE(s.coolant);
  EXPECT_EQ(s.tool, 5u);
  EXPECT_EQ(describe_plc(s), "20000 rpm CW coolant on tool 5");
}

TEST(Plc, EncodeIsTheInverse) {
  EXPECT_EQ(encode_plc({20000, true, true, 5}), 385895968u);
  EXPECT_EQ(encode_plc({0, false, false, 0}), 0u);
  EXPECT_EQ(encode_plc({kPlcMaxRpm, false, true, kPlcMaxTool}), 0xFEFFFFFFu);
  EXPECT_EQ(decode_plc(0xFEFFFFFFu).tool, 63u);
  EXPECT_FALSE(decode_plc(0xFEFFFFFFu).clockwise);
}

TEST(Plc, FieldsThatDoNotFitAreRefused) {
  EXPECT_THROW(encode_plc({kPlcMaxRpm + 1, false, false, 0}), std::invalid_argument);
  EXPECT_THROW(encode_plc({0, false, false, 64}), std::invalid_argument);
}

TEST(Plc, RegisterHoldsTheLastWord) {
  Plc plc;
  EXPECT_EQ(plc.word(), 0u);
  plc.load(385895968u);
  EXPECT_EQ(plc.state().tool, 5u);
}
