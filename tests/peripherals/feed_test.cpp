// Feedrate control: the per-tick rule at both ends and on turning back, and the constant-feed replay: exact at full
// feed, reversible, slower feeds hit every setpoint and keep events.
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

TEST(FeedInterpolator, StartsAtEitherEndTurnsBackAndStopsAtBoth) {
  FeedInterpolator p(3, true);
  EXPECT_TRUE(p.at_end());
  EXPECT_EQ(p.index(), 2u);
  EXPECT_EQ(p.move(), 2u);
  EXPECT_EQ(p.reached(), 2u);  // the starting setpoint's event rides on the first tick
  p.tick(-1000);
  EXPECT_EQ(p.index(), 1u);
  EXPECT_EQ(p.next_index(), 1u);
  EXPECT_EQ(p.move(), 2u);  // retracing the move into setpoint 2
  EXPECT_EQ(p.reached(), 1u);
  p.tick(-600);
  EXPECT_EQ(p.index(), 0u);
  EXPECT_EQ(p.next_index(), 1u);
  EXPECT_EQ(p.axis(10, 20), 14);
  EXPECT_EQ(p.move(), 1u);
  EXPECT_EQ(p.reached(), std::nullopt);  // setpoint 1 was reached by the tick before
  p.tick(-1000);
  EXPECT_TRUE(p.at_start());
  EXPECT_EQ(p.reached(), 0u);
  p.tick(-1000);  // held at the start: the move stays, no event
  EXPECT_TRUE(p.at_start());
  EXPECT_EQ(p.move(), 1u);
  EXPECT_EQ(p.reached(), std::nullopt);
  p.tick(500);
  EXPECT_EQ(p.axis(10, 20), 15);
  EXPECT_EQ(p.move(), 1u);
  EXPECT_EQ(p.reached(), std::nullopt);
  p.tick(500);
  EXPECT_EQ(p.reached(), 1u);  // forwards again, setpoint 1 fires again
  p.tick(1000);
  p.tick(1000);
  EXPECT_TRUE(p.at_end());
  EXPECT_EQ(p.index(), 2u);
  EXPECT_EQ(p.move(), 2u);
}

TEST(FeedInterpolator, NeedsASetpointAndAFeedInRange) {
  EXPECT_THROW(FeedInterpolator(0), std::invalid_argument);
  FeedInterpolator one(1);
  EXPECT_TRUE(one.at_start() && one.at_end());
  EXPECT_EQ(one.reached(), 0u);
  EXPECT_THROW(one.tick(kFeedMax + 1), vepro::dy10::Error);
}
