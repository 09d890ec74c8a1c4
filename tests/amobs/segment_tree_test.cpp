// The segment tree's distance queries against brute force over every segment: noisy curves (whose oriented
// boxes are thin), scattered segments, points and collinear runs, at query distances from 0 to beyond the set.
#include "amobs/segment_tree.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace vepro::amobs::detail {
namespace {

std::vector<Segment> noisy_circle(std::mt19937& rng, Point c, double radius, int n) {
  std::uniform_real_distribution<double> noise(-0.7, 0.7);
  std::vector<Point> pts;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / n;
    pts.push_back({std::round(c.x + radius * std::cos(a) + noise(rng)), std::round(c.y + radius * std::sin(a) + noise(rng))});
  }
  std::vector<Segment> out;
  for (int i = 0; i < n; ++i) out.push_back({pts[i], pts[(i + 1) % n], 0, true});
  return out;
}

void expect_like_brute_force(const std::vector<Segment>& segments, std::mt19937& rng, double extent, const char* what) {
  const SegmentTree tree(segments);
  std::uniform_real_distribution<double> coordinate(-extent, extent), reach(0, extent);
  for (int q = 0; q < 2000; ++q) {
    const Point p{coordinate(rng), coordinate(rng)};
    double best2 = INFINITY;
    for (const Segment& s : segments) best2 = std::min(best2, distance_squared(p, s));
    const double best = std::sqrt(best2);
    EXPECT_NEAR(tree.nearest(p), best, 1e-9 * (1 + best)) << what << " at (" << p.x << ", " << p.y << ")";
    // Reaches just inside and outside the nearest distance, and random ones.
    for (double r : {best * (1 - 1e-6), best * (1 + 1e-6) + 1e-9, reach(rng)}) {
      if (std::abs(r - best) < 1e-12 * (1 + best)) continue;
      EXPECT_EQ(tree.any_within(p, r), best < r) << what << " at (" << p.x << ", " << p.y << "), reach " << r;
    }
  }
}

TEST(SegmentTree, NoisyCurvesMatchBruteForce) {
  std::mt19937 rng(18);
  std::vector<Segment> segments = noisy_circle(rng, {0, 0}, 40000, 3000);
  const std::vector<Segment> hole = noisy_circle(rng, {5000, -3000}, 9000, 700);
  segments.insert(segments.end(), hole.begin(), hole.end());
  expect_like_brute_force(segments, rng, 60000, "noisy circles");
}

TEST(SegmentTree, ScatteredPointsAndCollinearSegmentsMatchBruteForce) {
  std::mt19937 rng(20);
  std::uniform_real_distribution<double> coordinate(-1000, 1000), length(-50, 50);
  std::vector<Segment> segments;
  for (int i = 0; i < 500; ++i) {
    const Point a{coordinate(rng), coordinate(rng)};
    segments.push_back({a, {a.x + length(rng), a.y + length(rng)}, i, false});
  }
  for (int i = 0; i < 40; ++i) segments.push_back({{coordinate(rng), 7}, {coordinate(rng), 7}, 600, false});  // one line
  for (int i = 0; i < 30; ++i) {
    const Point p{coordinate(rng), coordinate(rng)};
    segments.push_back({p, p, 700 + i, false});  // drill points
  }
  expect_like_brute_force(segments, rng, 1500, "scattered");
  expect_like_brute_force({segments.back()}, rng, 1500, "one point");
}

TEST(SegmentTree, EmptyTreeHasNothingWithinReach) {
  const SegmentTree tree({});
  EXPECT_FALSE(tree.any_within({0, 0}, 1e9));
  EXPECT_EQ(tree.nearest({0, 0}), INFINITY);
}

}  // namespace
}  // namespace vepro::amobs::detail
