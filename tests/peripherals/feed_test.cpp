// Feedrate control: exact at full feed, reversible, slower feeds hit every setpoint and keep events.
#include "peripherals/feed.h"

#include <gtest/gtest.h>

using namespace vepro::periph;

namespace {
SetpointBlock line(int points) {
  SetpointBlock s;
  s.dim = 2;
  for (int i = 0; i < points; ++i) {
    s.axes.push_back(i * 10);
    s.axes.push_back(-i * 3);
    s.plc.push_back(static_cast<uint32_t>(100 + i));
    s.flags.push_back(i == 2 ? kRapid | kEvent : 0);
    s.event.push_back(i == 2 ? 77 : 0);
  }
  return s;
}
int events(const SetpointBlock& s) {
  int n = 0;
  for (size_t i = 0; i < s.size(); ++i) n += (s.flags[i] & kEvent) ? 1 : 0;
  return n;
}
}  // namespace

TEST(Feed, FullFeedReproducesTheStream) {
  SetpointBlock s = line(6);
  EXPECT_EQ(resample(s, kFeedMax), s);
}

TEST(Feed, FullFeedBackwardsIsTheStreamReversed) {
  SetpointBlock s = line(6);
  SetpointBlock r = resample(s, -kFeedMax);
  ASSERT_EQ(r.size(), 6u);
  for (size_t i = 0; i < 6; ++i) EXPECT_EQ(r.row(i)[0], s.row(5 - i)[0]);
  EXPECT_EQ(events(r), 1);
}

TEST(Feed, HalfFeedDoublesTheSetpointsAndHitsEveryOne) {
  SetpointBlock s = line(6);
  SetpointBlock h = resample(s, kFeedMax / 2);
  ASSERT_EQ(h.size(), 11u);
  for (size_t i = 0; i < 6; ++i) EXPECT_EQ(h.row(2 * i)[0], s.row(i)[0]);
  EXPECT_EQ(h.row(1)[0], 5);
  EXPECT_EQ(h.row(1)[1], -1);  // -1.5 rounds half upwards
  EXPECT_EQ(events(h), 1);
  EXPECT_EQ(h.event[4], 77);
  EXPECT_TRUE(h.flags[3] & kRapid);  // on the rapid move into setpoint 2
  EXPECT_EQ(h.plc[3], 102u);
}

TEST(Feed, OddFeedsKeepEveryEventOnce) {
  SetpointBlock s = line(40);
  for (int64_t f : {1, 7, 333, 999, -1, -7, -333, -999}) EXPECT_EQ(events(resample(s, f)), 1) << f;
}

TEST(Feed, BadFeedIsRefused) {
  EXPECT_THROW(resample(line(3), 0), std::invalid_argument);
  EXPECT_THROW(resample(line(3), 1001), std::invalid_argument);
  EXPECT_EQ(resample(SetpointBlock{}, 500).size(), 0u);
}
