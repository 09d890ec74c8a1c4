// Offset semantics: side convention, orientation, order, open curves, degenerate inputs, thesis accuracy band.
#include "amobs/amobs.h"
#include "amobs/shapes.h"
#include "reference.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace vepro::amobs {
namespace {

using test::signed_area;

// Every point of every curve lies within `band` of distance |r| from the base curves, and none is NaN.
void expect_in_band(const std::vector<Polyline>& base, const std::vector<Polyline>& curves, double r, double band) {
  const Accuracy a = accuracy(base, curves, r);
  EXPECT_GE(a.min, -band) << "r = " << r;
  EXPECT_LE(a.max, band) << "r = " << r;
  for (const Polyline& c : curves)
    for (Point p : c.points) ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y));
}

bool contains(const Polyline& c, Point p) {  // even-odd
  bool in = false;
  for (std::size_t i = 0, n = c.points.size(); i < n; ++i) {
    const Point a = c.points[i], b = c.points[(i + 1) % n];
    if ((a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y)) in = !in;
  }
  return in;
}

TEST(Offset, SignSelectsOuterOrInnerWhateverThePointOrder) {
  for (bool ccw : {true, false}) {
    const std::vector<Polyline> base{test::circle(0, 0, 10000, 720, ccw)};
    const auto outer = offset(base, 1000), inner = offset(base, -1000);
    ASSERT_EQ(outer.size(), 1u);
    ASSERT_EQ(inner.size(), 1u);
    EXPECT_NEAR(outer[0].points[0].x, 11000, 2);
    EXPECT_NEAR(inner[0].points[0].x, 9000, 2);
    // Oriented like the base curve.
    EXPECT_EQ(signed_area(outer[0]) > 0, ccw);
    EXPECT_EQ(signed_area(inner[0]) > 0, ccw);
    expect_in_band(base, outer, 1000, 1);
    expect_in_band(base, inner, -1000, 1);
  }
}

TEST(Offset, PocketGoesInsideTheBoundaryAndAroundTheIslands) {
  // Islands given in both orientations: the region is even-odd, so both are holes.
  const std::vector<Polyline> base{test::rectangle(0, 0, 40000, 20000), test::circle(10000, 10000, 3000, 90, true),
                                   test::circle(30000, 10000, 3000, 90, false)};
  const auto pass = offset(base, -1000);
  ASSERT_EQ(pass.size(), 3u);
  // Ordered by base set: boundary first, then the islands in input order, each oriented like its island.
  EXPECT_TRUE(contains(pass[0], {20000, 10000}));
  EXPECT_TRUE(contains(pass[0], {1500, 1500}));
  EXPECT_FALSE(contains(pass[0], {500, 500}));
  EXPECT_TRUE(contains(pass[1], {10000, 10000}));
  EXPECT_TRUE(contains(pass[1], {10000, 13900}));
  EXPECT_FALSE(contains(pass[1], {10000, 14100}));
  EXPECT_TRUE(contains(pass[2], {30000, 10000}));
  EXPECT_GT(signed_area(pass[1]), 0);
  EXPECT_LT(signed_area(pass[2]), 0);
  expect_in_band(base, pass, -1000, 1);
  // The outside of the same region: around the boundary, and into the islands (they are not pocket area).
  const auto outside = offset(base, 1000);
  ASSERT_EQ(outside.size(), 3u);
  EXPECT_TRUE(contains(outside[0], {-900, 10000}));
  EXPECT_FALSE(contains(outside[0], {-1100, 10000}));
  EXPECT_TRUE(contains(outside[1], {10000, 11900}));
  EXPECT_FALSE(contains(outside[1], {10000, 12100}));
  // Islands merge with each other and the wall once the tool is wide enough: no loop left around them.
  EXPECT_EQ(offset(base, -6000).size(), 1u);
}

TEST(Offset, ZeroRadiusReturnsTheCleanedBaseSets) {
  const std::vector<Polyline> base{{{{0, 0}, {0, 0}, {10, 0}, {10, 10}, {0, 0}}, true}, {{{5, 5}, {6, 6}}, false}};
  const auto same = offset(base, 0);
  ASSERT_EQ(same.size(), 2u);
  EXPECT_EQ(same[0].points.size(), 3u);
  EXPECT_TRUE(same[0].closed);
  EXPECT_FALSE(same[1].closed);
}

TEST(Offset, RadiusLargerThanThePartLeavesNothingInside) {
  const std::vector<Polyline> base{shapes::club(2000)};
  EXPECT_TRUE(offset(base, -60000).empty());
  const auto around = offset(base, 200000);
  ASSERT_EQ(around.size(), 1u);
  // A sample of its points keeps the (grid-wide) distance queries cheap.
  const std::vector<Polyline> sample{{resample(around[0], 300, 0), true}};
  expect_in_band(base, sample, 200000, 1);
}

TEST(Offset, DuplicateAndCollinearPointsDoNotChangeTheResult) {
  const std::vector<Polyline> clean{test::rectangle(0, 0, 10000, 6000)};
  const std::vector<Polyline> noisy{{{{0, 0}, {0, 0}, {2500, 0}, {5000, 0}, {5000, 0}, {10000, 0}, {10000, 3000},
                                      {10000, 6000}, {0, 6000}, {0, 3000}, {0, 0}}, true}};
  for (double r : {-1500.0, -2999.0, 800.0}) {
    const auto a = offset(clean, r), b = offset(noisy, r);
    ASSERT_EQ(a.size(), b.size()) << r;
    EXPECT_LE(test::hausdorff(a, b), 0.5) << r;
  }
  EXPECT_TRUE(offset(clean, -3010).empty());
}

TEST(Offset, OutputIsDeterministic) {
  const std::vector<Polyline> base{shapes::doodle(4000)};
  const auto a = offset(base, -2500), b = offset(base, -2500);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].points.size(), b[i].points.size());
    for (std::size_t j = 0; j < a[i].points.size(); ++j) {
      EXPECT_EQ(a[i].points[j].x, b[i].points[j].x);
      EXPECT_EQ(a[i].points[j].y, b[i].points[j].y);
    }
  }
}

TEST(Offset, OpenCurvePositiveIsTheRightOfTravel) {
  const std::vector<Polyline> line{{{{0, 0}, {5000, 0}, {10000, 0}}, false}};
  const auto right = offset(line, 1000), left = offset(line, -1000);
  ASSERT_EQ(right.size(), 1u);
  ASSERT_EQ(left.size(), 1u);
  EXPECT_FALSE(right[0].closed);
  EXPECT_NEAR(right[0].points.front().y, -1000, 1e-9);
  EXPECT_NEAR(right[0].points.front().x, 0, 1e-9);
  EXPECT_NEAR(right[0].points.back().x, 10000, 1e-9);  // follows the travel direction
  EXPECT_NEAR(left[0].points.front().y, 1000, 1e-9);
  EXPECT_NEAR(left[0].points.front().x, 0, 1e-9);
  EXPECT_NEAR(left[0].points.back().x, 10000, 1e-9);
}

// Table 5-3 flips its profile every pass: the side of an open curve must not depend on its direction.
TEST(Offset, OpenProfileSideIsTheSameWhenFlipped) {
  const double R = 50000;
  Polyline arc{{}, false};
  for (int k = 0; k <= 1000; ++k) {  // from +X over the top to -X (counter-clockwise about the origin)
    const double a = 3.14159265358979323846 * k / 1000;
    arc.points.push_back({R * std::cos(a), R * std::sin(a)});
  }
  Polyline flipped{{arc.points.rbegin(), arc.points.rend()}, false};
  for (double r : {-7000.0, 3000.0}) {
    const auto forward = offset(std::vector<Polyline>{arc}, r), backward = offset(std::vector<Polyline>{flipped}, r);
    ASSERT_EQ(forward.size(), 1u) << r;
    ASSERT_EQ(backward.size(), 1u) << r;
    for (const auto* result : {&forward, &backward})
      for (const Point& p : (*result)[0].points) EXPECT_NEAR(std::hypot(p.x, p.y), R + r, 1.0) << r;
    // Each follows its own base's direction: the flipped profile's offset starts where the other ends.
    EXPECT_NEAR(forward[0].points.front().x, R + r, 1.0);
    EXPECT_NEAR(backward[0].points.front().x, -(R + r), 1.0);
  }
}

TEST(Offset, OpenCurveCornersAndSelfCrossings) {
  // An L: the right side of a left turn rounds the corner, the left side is trimmed at the miter.
  const std::vector<Polyline> ell{{{{0, 0}, {10000, 0}, {10000, 10000}}, false}};
  for (double r : {1000.0, -1000.0}) {
    const auto c = offset(ell, r);
    ASSERT_EQ(c.size(), 1u) << r;
    expect_in_band(ell, c, r, 1);
    EXPECT_NEAR(c[0].points.front().y, -r, 1e-9);
    EXPECT_NEAR(c[0].points.back().y, 10000, 1e-9);
  }
  // A path that crosses itself: an alpha loop. Its left side inside the loop becomes a closed curve.
  const std::vector<Polyline> alpha{{{{0, 0}, {20000, 0}, {20000, 10000}, {10000, 10000}, {10000, -10000}}, false}};
  const auto right = offset(alpha, 1000), left = offset(alpha, -1000);
  expect_in_band(alpha, right, 1000, 1);
  expect_in_band(alpha, left, -1000, 1);
  int closed_left = 0;
  for (const Polyline& c : left) closed_left += c.closed;
  EXPECT_EQ(closed_left, 1);
  EXPECT_EQ(left.size(), 3u);   // before the crossing, the loop inside, after the crossing
  EXPECT_EQ(right.size(), 2u);  // up to the crossing and on down; from the crossing round the loop to it again
}

TEST(Offset, TinyBaseSets) {
  // A single point is a drilled hole: a circle around it outside, nothing inside.
  const std::vector<Polyline> dot{{{{100, 100}}, true}};
  const auto ring = offset(dot, 500);
  ASSERT_EQ(ring.size(), 1u);
  expect_in_band(dot, ring, 500, 1);
  EXPECT_TRUE(offset(dot, -500).empty());
  // A closed two-point set is a slot outline.
  const std::vector<Polyline> slot{{{{0, 0}, {3000, 0}}, true}};
  const auto around = offset(slot, 500);
  ASSERT_EQ(around.size(), 1u);
  expect_in_band(slot, around, 500, 1);
  EXPECT_TRUE(offset(std::vector<Polyline>{}, 5).empty());
}

// Same curves, same bits.
void expect_same_curves(const std::vector<Polyline>& a, const std::vector<Polyline>& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].closed, b[i].closed) << what << ", curve " << i;
    ASSERT_EQ(a[i].points.size(), b[i].points.size()) << what << ", curve " << i;
    for (std::size_t j = 0; j < a[i].points.size(); ++j) {
      EXPECT_EQ(a[i].points[j].x, b[i].points[j].x) << what << ", curve " << i << " point " << j;
      EXPECT_EQ(a[i].points[j].y, b[i].points[j].y) << what << ", curve " << i << " point " << j;
    }
  }
}

TEST(Offset, DuplicateSetsCountOnce) {
  // A drill point given twice or three times is one hole, not two that cancel (even-odd) or two circles.
  const Polyline hole{{{100, 100}}, true};
  for (double r : {37.0, -37.0, 3478.0}) {
    const auto once = offset(std::vector{hole}, r);
    ASSERT_EQ(once.size(), r > 0 ? 1u : 0u);
    expect_same_curves(offset(std::vector{hole, hole}, r), once, "hole twice");
    expect_same_curves(offset(std::vector{hole, hole, hole}, r), once, "hole three times");
  }
  // A closed contour repeated: the same, reversed, from another start, or with a collinear extra point that the
  // simplification drops. The region is the contour's, so the results are those of one copy.
  const Polyline square = test::rectangle(0, 0, 1000, 1000);
  Polyline reversed = square, rotated{{{1000, 1000}, {0, 1000}, {0, 0}, {1000, 0}}, true};
  std::reverse(reversed.points.begin(), reversed.points.end());
  const Polyline extra{{{0, 0}, {500, 0}, {1000, 0}, {1000, 1000}, {0, 1000}}, true};
  for (double r : {37.0, -37.0, 300.0, -300.0, -600.0}) {
    const auto once = offset(std::vector{square}, r);
    ASSERT_EQ(once.size(), r > -500 ? 1u : 0u) << "r = " << r;
    for (const Polyline& copy : {square, reversed, rotated, extra})
      expect_same_curves(offset(std::vector{square, copy}, r), once, "square and a copy, r = " + std::to_string(r));
  }
  // Open paths repeated, also one given clockwise (it is walked backwards) and one given counter-clockwise.
  const Polyline path{{{0, 0}, {1000, 0}, {1000, 1000}}, false};
  Polyline backwards = path;
  std::reverse(backwards.points.begin(), backwards.points.end());
  for (double r : {37.0, -37.0}) {
    const auto once = offset(std::vector{path}, r);
    ASSERT_EQ(once.size(), 1u);
    expect_same_curves(offset(std::vector{path, path}, r), once, "path twice");
    expect_same_curves(offset(std::vector{path, backwards}, r), once, "path and its reverse");
  }
  // r = 0 returns one copy too, in the direction it was given (a clockwise path is walked backwards inside).
  EXPECT_EQ(offset(std::vector{square, rotated, hole, hole}, 0).size(), 2u);
  const auto given = offset(std::vector{backwards, path}, 0);
  ASSERT_EQ(given.size(), 1u);
  EXPECT_EQ(given[0].points.front().x, backwards.points.front().x);
  EXPECT_EQ(given[0].points.front().y, backwards.points.front().y);
}

TEST(Offset, CoincidentRawLoopsOfDifferentSets) {
  // An open point on a drilled hole has the hole's circle as its raw offset: the hole gives its circle, the open
  // point (which gives nothing alone) adds nothing, also twice (docs/design/amobs.md, "Side convention").
  const Polyline hole{{{100, 100}}, true}, point{{{100, 100}}, false};
  const auto circle = offset(std::vector{hole}, 37);
  ASSERT_EQ(circle.size(), 1u);
  expect_same_curves(offset(std::vector{hole, point}, 37), circle, "hole and open point");
  expect_same_curves(offset(std::vector{point, hole, point}, 37), circle, "open points around a hole");
  EXPECT_TRUE(offset(std::vector{hole, point}, -37).empty());
  EXPECT_TRUE(offset(std::vector{point, point}, 37).empty());
  // A two-point open set on a slot: outside, the slot's outline (its side of the segment is on it); inside the
  // slot, which has no inside, the open set's own offset.
  const Polyline slot{{{0, 0}, {1000, 0}}, true}, segment{{{0, 0}, {1000, 0}}, false};
  expect_same_curves(offset(std::vector{slot, segment}, 37), offset(std::vector{slot}, 37), "slot and segment, r > 0");
  const auto inner = offset(std::vector{slot, segment}, -37);
  ASSERT_EQ(inner.size(), 1u);
  EXPECT_FALSE(inner[0].closed);
  EXPECT_NEAR(inner[0].points.front().y, 37, 1e-9);
  EXPECT_NEAR(inner[0].points.back().x, 1000, 1e-9);
  // A straight path given both ways (neither turns, so neither is walked backwards): each gives its right side
  // outwards, its left side inwards, in its own direction, ordered by set.
  const Polyline there{{{0, 0}, {1000, 0}}, false}, back{{{1000, 0}, {0, 0}}, false};
  for (double r : {37.0, -37.0}) {
    const auto both = offset(std::vector{there, back}, r);
    ASSERT_EQ(both.size(), 2u) << "r = " << r;
    const double side = r > 0 ? -37 : 37;  // the first set's offset: its right side is y < 0
    EXPECT_NEAR(both[0].points.front().x, 0, 1e-9);
    EXPECT_NEAR(both[0].points.front().y, side, 1e-9);
    EXPECT_NEAR(both[0].points.back().x, 1000, 1e-9);
    EXPECT_NEAR(both[1].points.front().x, 1000, 1e-9);
    EXPECT_NEAR(both[1].points.front().y, -side, 1e-9);
    EXPECT_NEAR(both[1].points.back().x, 0, 1e-9);
    expect_in_band({there, back}, both, r, 1);
  }
}

TEST(Offset, ThesisAccuracyBandOnClubAndDoodle) {
  // δ² <= 8 r ε holds for both (δ ≈ 47 and 37 µm, ε = 1 µm, r >= 2.5 mm): e(j) stays within ±10 µm.
  for (const Polyline& base : {shapes::club(10000), shapes::doodle(20000)})
    for (double r : {-12500.0, -7500.0, -2500.0, 2500.0, 7500.0, 12500.0}) {
      const std::vector<Polyline> sets{base};
      const auto curves = offset(sets, r);
      for (const Polyline& c : curves) EXPECT_TRUE(c.closed);
      expect_in_band(sets, curves, r, 10);
    }
}

TEST(Offset, RejectsBadInput) {
  const std::vector<Polyline> nan{{{{0, 0}, {NAN, 1}, {2, 2}}, true}};
  EXPECT_THROW(offset(nan, 5), std::invalid_argument);
  const std::vector<Polyline> ok{test::rectangle(0, 0, 10, 10)};
  EXPECT_THROW(offset(ok, INFINITY), std::invalid_argument);
  EXPECT_THROW(offset(ok, 1, Options{.tolerance = 0}), std::invalid_argument);
  EXPECT_THROW(offset(ok, 1, Options{.tolerance = 1, .grid = 0}), std::invalid_argument);
}

}  // namespace
}  // namespace vepro::amobs
