// The G-code fitter on synthetic runs: lines, arcs, helices, full circles, tiny arcs, noise, reversals; every point
// within the tolerance of the moves as LinuxCNC interprets them (gcode_path.h).
#include "export/gcode_fit.h"

#include "tests/support/gcode_path.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace vepro::output {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTolerance = 5;  // counts: 5 um at 1000 counts/mm

using Points = std::vector<output::CountPoint3>;

// Points along a circle about (cx, cy) of radius r from angle a0 through `sweep` (signed), Z from z0 to z1, one
// every `step` counts of arc, each rounded to counts.
Points arc(double cx, double cy, double r, double a0, double sweep, double z0, double z1, double step = 50) {
  Points p;
  const int n = std::max(2, static_cast<int>(std::ceil(std::fabs(sweep) * r / step)));
  for (int i = 0; i <= n; ++i) {
    const double a = a0 + sweep * i / n;
    p.push_back({std::llround(cx + r * std::cos(a)), std::llround(cy + r * std::sin(a)), std::llround(z0 + (z1 - z0) * i / n)});
  }
  return p;
}

Points line(output::CountPoint3 a, output::CountPoint3 b, int n) {
  Points p;
  for (int i = 0; i <= n; ++i) {
    output::CountPoint3 q;
    for (int k = 0; k < 3; ++k) q[k] = a[k] + std::llround(double(b[k] - a[k]) * i / n);
    p.push_back(q);
  }
  return p;
}

void append(Points& to, const Points& more) { to.insert(to.end(), more.begin() + (to.empty() ? 0 : 1), more.end()); }

// The moves as a path from the run's first point, each ending on a point of the run.
std::vector<test::PathMove> path(const Points& p, const std::vector<output::FittedMove>& moves) {
  std::vector<test::PathMove> out;
  std::array<double, 3> at{double(p[0][0]), double(p[0][1]), double(p[0][2])};
  std::size_t previous = 0;
  for (const output::FittedMove& m : moves) {
    EXPECT_GT(m.end, previous);
    previous = m.end;
    test::PathMove pm;
    pm.start = at;
    pm.end = {double(p[m.end][0]), double(p[m.end][1]), double(p[m.end][2])};
    pm.arc = m.arc;
    pm.center = {double(m.center[0]), double(m.center[1])};
    pm.rotation = m.clockwise ? -1 : 1;
    out.push_back(pm);
    at = pm.end;
  }
  EXPECT_EQ(previous, p.size() - 1) << "the moves end at the run's last point";
  return out;
}

// Fits the run and checks every point against the moves; returns the moves.
std::vector<output::FittedMove> fit_checked(const Points& p, double tolerance = kTolerance) {
  const std::vector<output::FittedMove> moves = output::fit_moves(p, tolerance, true);
  std::vector<std::array<double, 3>> q;
  for (const output::CountPoint3& c : p) q.push_back({double(c[0]), double(c[1]), double(c[2])});
  EXPECT_LE(test::largest_deviation(q, path(p, moves)), tolerance + 1e-9);
  return moves;
}

TEST(GcodeFit, AStraightRunIsOneLineAndAStraightPlungeOneMove) {
  const auto edge = fit_checked(line({0, 0, -1000}, {80000, 0, -1000}, 1600));  // an 80 mm edge, 50 um steps
  ASSERT_EQ(edge.size(), 1u);
  EXPECT_FALSE(edge[0].arc);
  const auto slanted = fit_checked(line({100, -300, 0}, {-23456, 17890, -1500}, 977));  // a ramp along a line
  EXPECT_EQ(slanted.size(), 1u);
  const auto plunge = fit_checked(line({5000, 5000, 2000}, {5000, 5000, -1500}, 100));
  ASSERT_EQ(plunge.size(), 1u);
  EXPECT_FALSE(plunge[0].arc);
}

TEST(GcodeFit, ACornerIsTwoLines) {
  Points p = line({0, 0, 0}, {10000, 0, 0}, 200);
  append(p, line({10000, 0, 0}, {10000, 10000, 0}, 200));
  const auto moves = fit_checked(p);
  ASSERT_EQ(moves.size(), 2u);
  EXPECT_EQ(moves[0].end, 200u);
}

TEST(GcodeFit, ArcsTurnTheWayThePointsDoAboutTheirCentre) {
  const auto ccw = fit_checked(arc(3000, -2000, 12000, 0.3, 2.0, 0, 0));
  ASSERT_EQ(ccw.size(), 1u);
  EXPECT_TRUE(ccw[0].arc);
  EXPECT_FALSE(ccw[0].clockwise);
  EXPECT_NEAR(ccw[0].center[0], 3000, 2);
  EXPECT_NEAR(ccw[0].center[1], -2000, 2);
  const auto cw = fit_checked(arc(0, 0, 12000, 0.3, -4.0, 0, 0));
  ASSERT_EQ(cw.size(), 1u);
  EXPECT_TRUE(cw[0].arc && cw[0].clockwise);
}

TEST(GcodeFit, AHelixIsOneArcWithZ) {
  // A helix entry: 3 mm radius, 1 mm down in 0.9 of a turn.
  const auto moves = fit_checked(arc(0, 0, 3000, 0, -0.9 * 2 * kPi, 2000, 1000));
  ASSERT_EQ(moves.size(), 1u);
  EXPECT_TRUE(moves[0].arc);
}

TEST(GcodeFit, AFullCircleEndsWhereItStarts) {
  const Points p = arc(0, 0, 10000, 1.0, 2 * kPi, -500, -500);
  ASSERT_EQ(p.front(), p.back());
  const auto moves = fit_checked(p);
  ASSERT_EQ(moves.size(), 1u);
  EXPECT_TRUE(moves[0].arc);
  EXPECT_EQ(moves[0].end, p.size() - 1);
  // Two turns of a helix are two arcs at least: an arc turns at most once.
  const auto two_turns = fit_checked(arc(0, 0, 10000, 1.0, 4 * kPi, 0, -2000));
  EXPECT_GE(two_turns.size(), 2u);
}

TEST(GcodeFit, AlmostFullCirclesStopShortOfAmbiguity) {
  // Ends 3 counts short of the start: a controller could read it as a full circle or a tiny arc.
  Points p = arc(0, 0, 10000, 0, 2 * kPi - 0.0003, 0, 0, 50);
  ASSERT_NE(p.front(), p.back());
  const auto moves = fit_checked(p);
  EXPECT_GE(moves.size(), 2u);
}

TEST(GcodeFit, TinyArcsStayWithinTolerance) {
  // Radius 8 counts: too small for an arc, lines within 5 counts.
  fit_checked(arc(100, 100, 8, 0, 2 * kPi, 0, 0, 2));
  // Radius 200 counts (0.2 mm) with 10-count steps: arcs.
  const auto small = fit_checked(arc(0, 0, 200, 0, kPi, 0, 0, 10));
  EXPECT_LE(small.size(), 2u);
}

TEST(GcodeFit, NoisySamplesStayWithinTolerance) {
  std::mt19937 random(7);
  std::uniform_int_distribution<int> noise(-2, 2);
  Points p = arc(0, 0, 20000, 0, 3.0, 0, 0);
  for (std::size_t i = 1; i + 1 < p.size(); ++i) p[i][0] += noise(random), p[i][1] += noise(random);
  const auto moves = fit_checked(p);
  EXPECT_LT(moves.size(), p.size() / 20) << "noise within the tolerance still fits long arcs";
  Points straight = line({0, 0, 0}, {50000, 20000, 0}, 1000);
  for (std::size_t i = 1; i + 1 < straight.size(); ++i) straight[i][0] += noise(random), straight[i][1] += noise(random);
  EXPECT_LE(fit_checked(straight).size(), 3u);
}

TEST(GcodeFit, AReversalIsNeverMergedAway) {
  Points p = line({0, 0, 0}, {10000, 0, 0}, 100);
  append(p, line({10000, 0, 0}, {4000, 0, 0}, 60));  // back along the same line
  const auto moves = fit_checked(p);
  ASSERT_EQ(moves.size(), 2u);
  EXPECT_EQ(moves[0].end, 100u);
  // Back along the same arc.
  Points a = arc(0, 0, 10000, 0, 1.5, 0, 0);
  const std::size_t turn = a.size() - 1;
  append(a, arc(0, 0, 10000, 1.5, -1.0, 0, 0));
  const auto arcs = fit_checked(a);
  ASSERT_GE(arcs.size(), 2u);
  EXPECT_EQ(arcs[0].end, turn);
  // A back step within a line's run but beyond the tolerance.
  Points jog = line({0, 0, 0}, {1000, 0, 0}, 10);
  jog.insert(jog.begin() + 6, output::CountPoint3{480, 0, 0});
  EXPECT_GE(fit_checked(jog).size(), 3u);
}

TEST(GcodeFit, APointPastAnArcsEndIsMeasuredToThatEnd) {
  // The last but one point lies 3.4 counts outside the circle and 4.4 counts past the end's angle: within
  // tolerance of the circle, 5.4 counts from the arc's end.
  Points p = arc(0, 0, 10000, 0, 1.0, 0, 0);
  ASSERT_EQ(p.back(), (output::CountPoint3{5403, 8415, 0}));
  p.insert(p.end() - 1, output::CountPoint3{5401, 8420, 0});
  fit_checked(p);
}

TEST(GcodeFit, ToleranceZeroIsOneLinePerPoint) {
  const Points p = line({0, 0, 0}, {1000, 0, 0}, 10);
  const auto moves = output::fit_moves(p, 0, true);
  ASSERT_EQ(moves.size(), 10u);
  for (std::size_t i = 0; i < moves.size(); ++i) EXPECT_EQ(moves[i].end, i + 1);
  EXPECT_THROW(output::fit_moves(p, -1, true), std::invalid_argument);
  EXPECT_THROW(output::fit_moves(p, NAN, true), std::invalid_argument);
}

TEST(GcodeFit, RandomWigglesStayWithinTolerance) {
  std::mt19937 random(11);
  std::uniform_real_distribution<double> turn(-0.4, 0.4), length(20, 400);
  for (int trial = 0; trial < 20; ++trial) {
    Points p{{0, 0, 0}};
    double heading = 0, x = 0, y = 0, z = 0;
    for (int i = 0; i < 400; ++i) {
      heading += trial % 2 ? turn(random) : turn(random) * 0.05;
      const double d = length(random);
      x += d * std::cos(heading), y += d * std::sin(heading), z -= trial % 3 == 0 ? 3 : 0;
      const output::CountPoint3 q{std::llround(x), std::llround(y), std::llround(z)};
      if (q != p.back()) p.push_back(q);
    }
    fit_checked(p);
    fit_checked(p, 20);
  }
}

}  // namespace
}  // namespace vepro::output
