// The DCU: SIL-limited interpolation with exact endpoints, rapid moves over the safe Z, OE, PLC and events.
#include "peripherals/dcu.h"

#include <gtest/gtest.h>

#include <cstdlib>

#include "peripherals/fault.h"

using namespace vepro::periph;

namespace {
struct Rig {
  explicit Rig(int dim = 3, int32_t sil = 1, size_t block = 4096) : sink(dim), dcu({dim, sil}, sink, block) {}
  const SetpointBlock& finish() {
    dcu.finish(pos);
    return sink.stream;
  }
  MemorySink sink;
  Dcu dcu;
  std::vector<int32_t> pos = std::vector<int32_t>(3, 0);
};
Curve xz(std::vector<int32_t> x, std::vector<int32_t> z, std::vector<uint32_t> starts = {}) {
  Curve c;
  c.set_axis(1, std::move(x), starts);
  c.set_axis(3, std::move(z), starts);
  return c;
}
std::vector<int32_t> row(const SetpointBlock& b, size_t i) {
  auto r = b.row(i);
  return {r.begin(), r.end()};
}
}  // namespace

TEST(Dcu, FirstOutputStartsAtThePositionRegistersThenRapidsToTheCurve) {
  Rig rig;
  rig.pos = {0, 7, 0};
  rig.dcu.out(xz({10, 20}, {1, 2}), rig.pos, {false, true, std::nullopt});
  const SetpointBlock& s = rig.finish();
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(row(s, 0), (std::vector<int32_t>{0, 7, 0}));
  EXPECT_FALSE(s.rapid(0));
  EXPECT_EQ(row(s, 1), (std::vector<int32_t>{10, 7, 1}));  // Y comes from the position register
  EXPECT_TRUE(s.rapid(1));
  EXPECT_EQ(row(s, 2), (std::vector<int32_t>{20, 7, 2}));
  EXPECT_FALSE(s.rapid(2));
  EXPECT_EQ(rig.pos, (std::vector<int32_t>{20, 7, 2}));  // the last point is left in the registers
}

TEST(Dcu, InterpolationNeverStepsMoreThanSilAndEndsExactly) {
  for (int32_t sil : {1, 3, 7, 1000}) {
    Rig rig(3, sil);
    rig.pos = {0, 0, 0};
    rig.dcu.out(xz({0, 1000, -357, -357, 4}, {0, 13, 999, 999, -2}), rig.pos, {true, true, std::nullopt});
    const SetpointBlock& s = rig.finish();
    for (size_t i = 1; i < s.size(); ++i)
      for (int k = 0; k < 3; ++k) EXPECT_LE(std::abs(s.row(i)[k] - s.row(i - 1)[k]), sil) << "sil " << sil << " row " << i;
    EXPECT_EQ(row(s, s.size() - 1), (std::vector<int32_t>{4, 0, -2}));
    // The listed points are all hit exactly.
    auto hits = [&](int32_t x, int32_t z) {
      for (size_t i = 0; i < s.size(); ++i)
        if (s.row(i)[0] == x && s.row(i)[2] == z) return true;
      return false;
    };
    EXPECT_TRUE(hits(1000, 13));
    EXPECT_TRUE(hits(-357, 999));
    // At SIL 1 a segment takes as many setpoints as its longest axis moves; the repeated point adds none.
    if (sil == 1) {
      EXPECT_EQ(s.size(), 1u + 1000 + 1357 + 1001);
    }
  }
}

TEST(Dcu, RapidMoveGoesUpAcrossAndDown) {
  Rig rig;
  rig.pos = {0, 0, 0};
  Motion m{false, true, 50};
  rig.dcu.out(xz({0, 1}, {0, 0}), rig.pos, m);
  rig.dcu.out(xz({9, 10}, {-3, -3}), rig.pos, m);
  const SetpointBlock& s = rig.finish();
  ASSERT_EQ(s.size(), 6u);
  EXPECT_EQ(row(s, 2), (std::vector<int32_t>{1, 0, 50}));   // up
  EXPECT_EQ(row(s, 3), (std::vector<int32_t>{9, 0, 50}));   // across
  EXPECT_EQ(row(s, 4), (std::vector<int32_t>{9, 0, -3}));   // down onto the curve
  for (size_t i : {2u, 3u, 4u}) EXPECT_TRUE(s.rapid(i));
  EXPECT_FALSE(s.rapid(5));
}

TEST(Dcu, PiecesAreJoinedByRapidMoves) {
  Rig rig;
  rig.dcu.out(xz({0, 5, 100, 105}, {0, 0, 0, 0}, {0, 2}), rig.pos, {false, true, std::nullopt});
  const SetpointBlock& s = rig.finish();
  ASSERT_EQ(s.size(), 4u);  // start point 0 is the first piece's first point: no rapid
  EXPECT_FALSE(s.rapid(1));
  EXPECT_TRUE(s.rapid(2));
  EXPECT_EQ(row(s, 2)[0], 100);
}

TEST(Dcu, OutputDisabledMovesWithoutEmitting) {
  Rig rig;
  rig.dcu.out(xz({0, 500}, {0, 0}), rig.pos, {true, false, std::nullopt});
  EXPECT_EQ(rig.dcu.setpoints(), 0u);
  EXPECT_EQ(rig.pos[0], 500);
  rig.dcu.out(xz({500, 503}, {0, 0}), rig.pos, {true, true, std::nullopt});
  const SetpointBlock& s = rig.finish();
  ASSERT_EQ(s.size(), 3u);  // continues from where the tool is: no rapid, three steps
  EXPECT_EQ(row(s, 0)[0], 501);
}

TEST(Dcu, EmptyCurveMovesToThePositionRegisters) {
  Rig rig(3, 2);
  rig.dcu.out(xz({0, 4}, {0, 0}), rig.pos, {true, true, std::nullopt});
  rig.pos = {0, 0, 0};
  rig.dcu.move_to(rig.pos, {true, true, std::nullopt});
  const SetpointBlock& s = rig.finish();
  EXPECT_EQ(row(s, s.size() - 1), (std::vector<int32_t>{0, 0, 0}));
  EXPECT_EQ(s.size(), 5u);  // 0, 2, 4, then back 2, 0
  EXPECT_FALSE(s.rapid(4));
}

TEST(Dcu, PlcAndEventsRideOnTheSetpoints) {
  Rig rig(3, 1, 2);  // tiny blocks: the sink sees the stream in pieces
  rig.dcu.event(11);
  rig.dcu.plc().load(385895968u);
  rig.dcu.out(xz({0, 1, 2}, {0, 0, 0}), rig.pos, {false, true, std::nullopt});
  rig.dcu.event(12);
  rig.dcu.event(13);
  rig.dcu.plc().load(0);
  rig.dcu.out(xz({2, 3}, {0, 0}), rig.pos, {false, true, std::nullopt});
  const SetpointBlock& s = rig.finish();
  ASSERT_EQ(s.size(), 5u);  // 0 1 2 3, then a hold setpoint for the event left over
  EXPECT_EQ(s.plc[0], 385895968u);
  EXPECT_EQ(s.plc[3], 0u);
  EXPECT_EQ(s.flags[0] & kEvent, kEvent);
  EXPECT_EQ(s.event[0], 11);
  EXPECT_EQ(s.flags[1] & kEvent, 0);
  EXPECT_EQ(s.event[3], 12);
  EXPECT_EQ(s.event[4], 13);
  EXPECT_EQ(row(s, 4), row(s, 3));
}

TEST(Dcu, CurveAxesBeyondDimAreRefused) {
  Rig rig(2);
  rig.pos = {0, 0};
  EXPECT_THROW(rig.dcu.out(xz({1}, {1}), rig.pos, {}), FaultError);
  EXPECT_THROW(Dcu({3, 0}, rig.sink), std::invalid_argument);
}
