// The streaming cursor (forward, backward, seek) and the variable-rate interpolator over ΔY10 images.
#include "dy10/stream.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

namespace vepro::dy10 {
namespace {

using ::testing::ElementsAreArray;

std::vector<int64_t> trajectory(std::size_t length, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<int64_t> y;
  int64_t position = -5000, velocity = 3;
  for (std::size_t k = 0; k < length; ++k) {
    if (rng() % 40 == 0) velocity += static_cast<int64_t>(rng() % 5) - 2;
    position += velocity + (rng() % 9 == 0 ? static_cast<int64_t>(rng() % 3) - 1 : 0);
    y.push_back(position);
  }
  return y;
}

TEST(Dy10Cursor, ForwardBackwardAndSeekAgreeWithDecode) {
  for (int order : {0, 1, 2, 3, 7, 15})
    for (uint32_t interval : {1u, 7u, 64u, 4096u}) {
      const std::vector<int64_t> y = trajectory(1000, order * 31 + interval);
      const std::vector<uint32_t> image = encode(y, order);
      Cursor cursor(image, interval);
      ASSERT_EQ(cursor.size(), y.size());
      EXPECT_EQ(cursor.words_used(), image.size());

      std::vector<int64_t> forward, backward;
      while (auto v = cursor.next()) forward.push_back(*v);
      EXPECT_FALSE(cursor.next().has_value());
      while (auto v = cursor.previous()) backward.push_back(*v);
      EXPECT_FALSE(cursor.previous().has_value());
      EXPECT_THAT(forward, ElementsAreArray(y)) << order << "/" << interval;
      std::reverse(backward.begin(), backward.end());
      EXPECT_THAT(backward, ElementsAreArray(y)) << order << "/" << interval;

      std::mt19937_64 rng(interval);
      for (int probe = 0; probe < 200; ++probe) {
        const uint32_t k = static_cast<uint32_t>(rng() % y.size());
        cursor.seek(k);
        ASSERT_EQ(cursor.next(), y[k]) << "seek " << k;
        ASSERT_EQ(cursor.at(k), y[k]);
      }
    }
}

TEST(Dy10Cursor, DirectionChangesMidStream) {
  const std::vector<int64_t> y = trajectory(3000, 5);
  const std::vector<uint32_t> image = encode(y, 2);
  Cursor cursor(image, 100);
  cursor.seek(1500);
  for (int i = 0; i < 250; ++i) ASSERT_EQ(cursor.next(), y[1500 + i]);
  for (int i = 0; i < 600; ++i) ASSERT_EQ(cursor.previous(), y[1749 - i]);
  EXPECT_EQ(cursor.position(), 1150u);
}

TEST(Dy10Cursor, RefusesBadImagesAndPositions) {
  std::vector<uint32_t> image = encode(trajectory(100, 1), 2);
  image.back() ^= 1;  // the last field's padding
  EXPECT_THROW(Cursor{image}, Error);
  const std::vector<uint32_t> good = encode(trajectory(100, 1), 2);
  Cursor cursor(good);
  EXPECT_THROW(cursor.at(100), Error);
  EXPECT_THROW(cursor.seek(101), Error);
  EXPECT_NO_THROW(cursor.seek(100));
  EXPECT_THROW((Cursor{good, 0}), Error);
}

TEST(Dy10Cursor, EmptyImage) {
  const std::vector<uint32_t> image = encode(std::vector<int64_t>{}, 3);
  Cursor cursor(image);
  EXPECT_EQ(cursor.size(), 0u);
  EXPECT_FALSE(cursor.next().has_value());
  EXPECT_FALSE(cursor.previous().has_value());
  EXPECT_THROW((Feeder{cursor, 10}), Error);
}

TEST(Dy10Interpolator, FullFeedReproducesTheSamples) {
  const std::vector<int64_t> y = trajectory(2000, 9);
  const std::vector<uint32_t> image = encode(y, 2);
  for (int64_t f_max : {int64_t{1}, int64_t{7}, int64_t{1000}, int64_t{INT32_MAX}}) {
    Cursor cursor(image, 128);
    Feeder feeder(cursor, f_max);
    std::vector<int64_t> out = {feeder.current().position};
    while (!feeder.phase().at_end()) {
      const Setpoint s = feeder.tick(f_max);
      out.push_back(s.position);
      // At full feed the by-products are the decoder's first and second differences.
      const std::size_t k = out.size() - 1;
      ASSERT_EQ(s.velocity, y[k] - y[k - 1]);
      if (k >= 2) {
        ASSERT_EQ(s.acceleration, y[k] - 2 * y[k - 1] + y[k - 2]);
      }
    }
    EXPECT_THAT(out, ElementsAreArray(y)) << "f_max " << f_max;
  }
}

TEST(Dy10Interpolator, FractionalFeedFollowsTheChord) {
  const std::vector<int64_t> y = {0, 10, 30, 30, -5};
  Interpolator phase(y.size(), 4);
  std::vector<int64_t> out;
  for (int tick = 0; tick < 16; ++tick) {
    phase.tick(1);
    out.push_back(phase.interpolate(y[phase.index()], phase.index() + 1 < y.size() ? y[phase.index() + 1] : 0));
  }
  // Quarter steps, rounded to nearest with halves upwards: -35/4 = -8.75 -> -9, -17.5 -> -17, -26.25 -> -26.
  EXPECT_THAT(out, ElementsAreArray({3, 5, 8, 10, 15, 20, 25, 30, 30, 30, 30, 30, 21, 13, 4, -5}));
  EXPECT_TRUE(phase.at_end());
}

TEST(Dy10Interpolator, ReversalAndCleanStopsAtBothEnds) {
  const std::vector<int64_t> y = trajectory(50, 3);
  const std::vector<uint32_t> image = encode(y, 2);
  Cursor cursor(image, 16);
  Feeder feeder(cursor, 10);
  // Backwards from the start: it stays put.
  for (int i = 0; i < 5; ++i) EXPECT_EQ(feeder.tick(-10).position, y[0]);
  EXPECT_TRUE(feeder.phase().at_start());
  EXPECT_EQ(feeder.current().velocity, 0);
  // Forward 3.5 samples in 7 ticks of 5, then back the same way: the same setpoints mirrored.
  std::vector<int64_t> there, back;
  for (int i = 0; i < 7; ++i) there.push_back(feeder.tick(5).position);
  for (int i = 0; i < 7; ++i) back.push_back(feeder.tick(-5).position);
  EXPECT_TRUE(feeder.phase().at_start());
  std::reverse(back.begin(), back.end());
  back.erase(back.begin());
  back.push_back(there.back());
  EXPECT_THAT(back, ElementsAreArray(there));
  // Past the end at full feed: it stops on the last sample and holds it.
  for (int i = 0; i < 60; ++i) feeder.tick(10);
  EXPECT_TRUE(feeder.phase().at_end());
  EXPECT_EQ(feeder.current().position, y.back());
  EXPECT_EQ(feeder.current().velocity, 0);
  EXPECT_EQ(feeder.tick(0).position, y.back());
  EXPECT_EQ(feeder.tick(-10).position, y[y.size() - 2]);
}

TEST(Dy10Interpolator, RefusesBadParameters) {
  EXPECT_THROW(Interpolator(0, 10), Error);
  EXPECT_THROW(Interpolator(10, 0), Error);
  EXPECT_THROW(Interpolator(10, int64_t{INT32_MAX} + 1), Error);
  Interpolator phase(10, 10);
  EXPECT_THROW(phase.tick(11), Error);
  EXPECT_THROW(phase.tick(-11), Error);
  EXPECT_THROW(phase.seek(10), Error);
  phase.seek(9);
  EXPECT_TRUE(phase.at_end());
}

TEST(Dy10Interpolator, ExtremeNeighboursDoNotOverflow) {
  Interpolator phase(2, 3);
  phase.tick(2);
  const int64_t lo = std::numeric_limits<int64_t>::min(), hi = std::numeric_limits<int64_t>::max();
  // lo + (2^64 - 1) * 2/3 = lo + 12297829382473034410 (rounded), i.e. 3074457345618258602.
  EXPECT_EQ(phase.interpolate(lo, hi), int64_t{3074457345618258602});
  EXPECT_EQ(phase.interpolate(hi, lo), int64_t{-3074457345618258603});
}

}  // namespace
}  // namespace vepro::dy10
