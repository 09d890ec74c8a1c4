// Cross-check against Clipper 6's round offset: same number of closed loops, symmetric Hausdorff <= 10 µm.
#include "amobs/amobs.h"
#include "amobs/shapes.h"
#include "reference.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace vepro::amobs {
namespace {

using test::expect_matches_clipper;

TEST(ClipperCross, RandomStarShapedPolygons) {
  std::mt19937 rng(4);
  std::uniform_int_distribution<int> vertices(5, 40);
  std::uniform_real_distribution<double> inner(2000, 15000);
  for (int shape = 0; shape < 20; ++shape) {
    const int n = vertices(rng);
    const double r_min = inner(rng);
    const std::vector<Polyline> sets{test::random_star(rng, n, r_min, 20000)};
    for (double r : {300.0, 1500.0, 4000.0, 9000.0})
      for (double sign : {1.0, -1.0}) expect_matches_clipper(sets, sign * r, "star " + std::to_string(shape));
  }
}

TEST(ClipperCross, OuterBoundaryWithIslands) {
  std::mt19937 rng(7);
  for (int shape = 0; shape < 8; ++shape) {
    std::vector<Polyline> sets{shape % 2 ? test::rectangle(-30000, -20000, 30000, 20000)
                                         : test::random_star(rng, 24, 26000, 34000)};
    // Islands in a row, some close enough to merge with each other or with the boundary at larger radii.
    for (int i = 0; i < 3; ++i) {
      Polyline island = i == 1 ? test::random_star(rng, 9, 2500, 5000, -2000 + 1000 * shape, 3000)
                               : test::circle(-15000 + 15000 * i, -4000 + 1500 * shape, 3000 + 500 * i, 60 + i, i != 2);
      sets.push_back(island);
    }
    for (double r : {500.0, 2000.0, 4500.0, 9000.0})
      for (double sign : {1.0, -1.0}) expect_matches_clipper(sets, sign * r, "islands " + std::to_string(shape));
  }
}

TEST(ClipperCross, SelfIntersectingFigures) {
  // A lemniscate (figure eight) and random polygons whose edges cross many times (even-odd region).
  Polyline eight{{}, true};
  for (int i = 0; i < 400; ++i) {
    const double t = 2 * std::numbers::pi * i / 400, d = 1 + std::sin(t) * std::sin(t);
    eight.points.push_back({std::round(40000 * std::cos(t) / d), std::round(40000 * std::sin(t) * std::cos(t) / d)});
  }
  for (double r : {500.0, 3000.0, 6000.0, 12000.0})
    for (double sign : {1.0, -1.0}) expect_matches_clipper({eight}, sign * r, "figure eight");

  std::mt19937 rng(11);
  std::uniform_real_distribution<double> coordinate(-20000, 20000);
  for (int shape = 0; shape < 12; ++shape) {
    Polyline tangle{{}, true};
    for (int i = 0; i < 6 + shape; ++i) tangle.points.push_back({std::round(coordinate(rng)), std::round(coordinate(rng))});
    for (double r : {400.0, 2500.0, 7000.0})
      for (double sign : {1.0, -1.0}) expect_matches_clipper({tangle}, sign * r, "tangle " + std::to_string(shape));
  }
}

TEST(ClipperCross, NarrowNeckSplitsIntoSeveralLoops) {
  // Two discs joined by a 2 mm neck: the neck survives r = -0.9 mm and splits the pocket at r = -1.1 mm.
  ClipperLib::Paths parts;
  for (const Polyline& c : {test::circle(-15000, 0, 10000, 180), test::circle(15000, 0, 10000, 180),
                            test::circle(0, 22000, 6000, 120), test::rectangle(-15000, -1000, 15000, 1000),
                            test::rectangle(-600, 0, 600, 22000)}) {
    ClipperLib::Path p;
    for (Point q : c.points) p.push_back({std::llround(q.x), std::llround(q.y)});
    parts.push_back(p);
  }
  ClipperLib::Clipper u;
  u.AddPaths(parts, ClipperLib::ptSubject, true);
  ClipperLib::Paths merged;
  u.Execute(ClipperLib::ctUnion, merged, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
  ASSERT_EQ(merged.size(), 1u);
  Polyline dumbbell{{}, true};
  for (const auto& p : merged[0]) dumbbell.points.push_back({double(p.X), double(p.Y)});
  for (double r : {-500.0, -900.0, -1100.0, -3000.0, -7000.0, 2000.0, 8000.0})
    expect_matches_clipper({dumbbell}, r, "dumbbell");
  EXPECT_EQ(offset(std::vector{dumbbell}, -1100.0).size(), 3u);
}

// Clipper's round offset of drill points (one-point paths): the union of the discs, as closed loops.
std::vector<Polyline> clipper_discs(const std::vector<Polyline>& holes, double radius) {
  ClipperLib::Paths paths;
  for (const Polyline& h : holes) paths.push_back(test::clipper_path({{h.points[0]}, true}));
  return test::clipper_round(paths, ClipperLib::etOpenRound, radius);
}

TEST(ClipperCross, OverlappingDrillHoles) {
  // Drill points a few counts apart, also diagonally: the raw circles then have collinear overlapping chords
  // (they are translates along a chord direction), and the holes once gave no curve at all.
  for (const Point step : {Point{1, 0}, Point{1, 1}, Point{0, 3}, Point{10, 3}, Point{30, 30}, Point{60, 60}})
    for (int count : {2, 3, 9})
      for (double r : {37.0, 100.0, 1000.0}) {
        std::vector<Polyline> holes;
        for (int i = 0; i < count; ++i) holes.push_back({{{4095 + i * step.x, 4080 + i * step.y}}, true});
        const auto ours = offset(holes, r);
        const auto reference = clipper_discs(holes, r);
        const std::string what = std::to_string(count) + " holes " + std::to_string(step.x) + "," +
                                 std::to_string(step.y) + " apart, r = " + std::to_string(r);
        EXPECT_EQ(ours.size(), reference.size()) << what;
        for (const Polyline& c : ours) EXPECT_TRUE(c.closed) << what;
        EXPECT_LE(test::hausdorff(ours, reference), 10.0) << what;
      }
}

TEST(ClipperCross, TouchingAndDuplicateContours) {
  // Two squares sharing an edge: their outer raw offsets touch along collinear segments.
  const std::vector<Polyline> pair{test::rectangle(0, 0, 1000, 1000), test::rectangle(1000, 0, 2000, 1000)};
  for (double r : {37.0, 400.0, 3000.0}) expect_matches_clipper(pair, r, "squares sharing an edge");
  // A contour given twice counts once; Clipper gets one copy (even-odd would cancel two).
  std::mt19937 rng(5);
  for (int shape = 0; shape < 4; ++shape) {
    const Polyline star = test::random_star(rng, 12 + shape, 4000, 15000);
    Polyline copy = star;
    std::reverse(copy.points.begin(), copy.points.end());
    std::rotate(copy.points.begin(), copy.points.begin() + shape, copy.points.end());
    for (double r : {-2000.0, -300.0, 300.0, 2000.0}) {
      const auto ours = offset(std::vector{star, copy}, r);
      const auto reference = test::clipper_offset({star}, r);
      EXPECT_EQ(ours.size(), reference.size()) << "star " << shape << ", r = " << r;
      EXPECT_LE(test::hausdorff(ours, reference), 10.0) << "star " << shape << ", r = " << r;
    }
  }
}

TEST(ClipperCross, DenseQuantisedConcaveContourWithIslands) {
  // A Rabbit-like pocket (issue 4): a dense contour with deep concave notches, sampled at ~40 µm and rounded to
  // whole counts as imported drawings are, so segment directions carry rounding noise that large radii amplify
  // into many tiny near-tangential self-crossings of the raw offsets. Islands, one of them in a notch.
  std::vector<Polyline> sets{test::rounded(shapes::club(7000))};
  sets.push_back(test::rounded(test::circle(-5000, 4000, 6000, 950, false)));
  sets.push_back(test::rounded(test::circle(26000, -14000, 3500, 550, true)));
  sets.push_back(test::rounded(test::circle(-22000, 14000, 2500, 400, false)));
  for (double r : {1000.0, 5000.0, 9000.0, 12000.0})
    for (double sign : {1.0, -1.0}) expect_matches_clipper(sets, sign * r, "dense pocket");
}

TEST(ClipperCross, ThinFeaturesVanishAndSharpSpikes) {
  const std::vector<Polyline> sliver{test::rectangle(0, 0, 20000, 1000)};
  EXPECT_TRUE(offset(sliver, -600.0).empty());
  expect_matches_clipper(sliver, -400.0, "sliver");
  std::mt19937 rng(3);
  for (int spikes : {5, 8, 13}) {
    Polyline star{{}, true};
    for (int i = 0; i < 2 * spikes; ++i) {
      const double a = std::numbers::pi * i / spikes, r = i % 2 ? 2500 : 25000;
      star.points.push_back({std::round(r * std::cos(a)), std::round(r * std::sin(a))});
    }
    for (double r : {100.0, 700.0, 2000.0, 6000.0})
      for (double sign : {1.0, -1.0}) expect_matches_clipper({star}, sign * r, "spiky star " + std::to_string(spikes));
  }
}

}  // namespace
}  // namespace vepro::amobs
