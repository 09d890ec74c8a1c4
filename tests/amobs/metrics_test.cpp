// Resampling (GPB), concatenation start indices (GCO's C(1)) and the accuracy metric e(j).
#include "amobs/amobs.h"
#include "reference.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace vepro::amobs {
namespace {

TEST(Resample, ClosedCurveWrapsFromTheStartArcLength) {
  const Polyline square = test::rectangle(0, 0, 1000, 1000);
  const std::vector<Point> p = resample(square, 8, 250);
  ASSERT_EQ(p.size(), 8u);
  const std::vector<Point> expected{{250, 0}, {750, 0}, {1000, 250}, {1000, 750},
                                    {750, 1000}, {250, 1000}, {0, 750}, {0, 250}};
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_NEAR(p[i].x, expected[i].x, 1e-9) << i;
    EXPECT_NEAR(p[i].y, expected[i].y, 1e-9) << i;
  }
  const std::vector<Point> wrapped = resample(square, 8, 4250);
  EXPECT_NEAR(wrapped[0].x, 250, 1e-9);
}

TEST(Resample, OpenCurveEndsAtItsEnd) {
  const Polyline l{{{0, 0}, {300, 0}, {300, 100}}, false};
  const std::vector<Point> p = resample(l, 5, 0);
  ASSERT_EQ(p.size(), 5u);
  EXPECT_NEAR(p[1].x, 100, 1e-9);
  EXPECT_NEAR(p[4].x, 300, 1e-9);
  EXPECT_NEAR(p[4].y, 100, 1e-9);
  EXPECT_NEAR(p[3].y, 0, 1e-9);
  EXPECT_NEAR(p[3].x, 300, 1e-9);
  const std::vector<Point> late = resample(l, 2, 350);
  EXPECT_NEAR(late[0].y, 50, 1e-9);
}

TEST(Resample, RejectsBadArguments) {
  EXPECT_TRUE(resample(Polyline{}, 0, 0).empty());
  EXPECT_THROW(resample(Polyline{}, 3, 0), std::invalid_argument);
  EXPECT_THROW(resample(test::rectangle(0, 0, 1, 1), 3, -1), std::invalid_argument);
  EXPECT_THROW(resample(test::rectangle(0, 0, 1, 1), 3, NAN), std::invalid_argument);
}

TEST(Concatenate, StartIndicesAreWhereEachCurveBegins) {
  const std::vector<Polyline> curves{test::rectangle(0, 0, 1, 1), {{{5, 5}, {6, 6}}, false}, test::circle(0, 0, 9, 7)};
  const Concatenation c = concatenate(curves);
  EXPECT_EQ(c.starts, (std::vector<std::size_t>{0, 4, 6}));
  ASSERT_EQ(c.points.size(), 13u);
  EXPECT_EQ(c.points[4].x, 5);
}

TEST(Accuracy, MeasuresDistanceMinusRadius) {
  const std::vector<Polyline> base{{{{0, 0}, {1000, 0}}, false}};
  const std::vector<Polyline> curves{{{{0, -98}, {500, -100}, {1000, -103}}, false}};
  const Accuracy a = accuracy(base, curves, 100);
  EXPECT_EQ(a.points, 3u);
  EXPECT_NEAR(a.min, -2, 1e-9);
  EXPECT_NEAR(a.max, 3, 1e-9);
  EXPECT_NEAR(a.mean, 1.0 / 3, 1e-9);
  EXPECT_NEAR(a.stddev, std::sqrt((4 + 0 + 9) / 3.0 - 1.0 / 9), 1e-9);
}

}  // namespace
}  // namespace vepro::amobs
