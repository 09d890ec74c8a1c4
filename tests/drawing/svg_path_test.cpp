// Path data parsing: every command absolute and relative, implicit repeats, reflections, arcs, errors.
#include "drawing/svg_path.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace vepro::drawing {
namespace {

void expect_near(drawing::Vec2 actual, drawing::Vec2 expected, double tolerance = 1e-9) {
  EXPECT_NEAR(actual.x, expected.x, tolerance);
  EXPECT_NEAR(actual.y, expected.y, tolerance);
}

drawing::Vec2 end_of(const drawing::Segment& s) { return drawing::point_at(s, 1); }

std::size_t error_offset(std::string_view d) {
  try {
    parse_path_data(d);
  } catch (const PathSyntaxError& e) {
    return e.offset;
  }
  ADD_FAILURE() << "no error for: " << d;
  return std::string_view::npos;
}

TEST(SvgPath, MoveLineAbsoluteAndRelative) {
  const auto paths = parse_path_data("M10,20 L30,40 l5-5");
  ASSERT_EQ(paths.size(), 1u);
  ASSERT_EQ(paths[0].segments.size(), 2u);
  expect_near(drawing::point_at(paths[0].segments[0], 0), {10, 20});
  expect_near(end_of(paths[0].segments[0]), {30, 40});
  expect_near(end_of(paths[0].segments[1]), {35, 35});
  EXPECT_FALSE(paths[0].closed);
}

TEST(SvgPath, ImplicitRepeatsAfterMovetoAreLinetos) {
  const auto abs = parse_path_data("M0 0 10 0 10 10");
  ASSERT_EQ(abs[0].segments.size(), 2u);
  expect_near(end_of(abs[0].segments[1]), {10, 10});
  const auto rel = parse_path_data("m1 1 10 0 0 10");
  ASSERT_EQ(rel[0].segments.size(), 2u);
  expect_near(end_of(rel[0].segments[1]), {11, 11});
  const auto repeated_l = parse_path_data("M0 0 L1 1 2 2 3 3");
  EXPECT_EQ(repeated_l[0].segments.size(), 3u);
}

TEST(SvgPath, HorizontalAndVertical) {
  const auto p = parse_path_data("M1 2 H5 V7 h-2 v-3 H0 10");  // H0 10: implicit repeat of H
  ASSERT_EQ(p[0].segments.size(), 6u);
  expect_near(end_of(p[0].segments[0]), {5, 2});
  expect_near(end_of(p[0].segments[1]), {5, 7});
  expect_near(end_of(p[0].segments[2]), {3, 7});
  expect_near(end_of(p[0].segments[3]), {3, 4});
  expect_near(end_of(p[0].segments[4]), {0, 4});
  expect_near(end_of(p[0].segments[5]), {10, 4});
}

TEST(SvgPath, CubicAbsoluteRelativeAndSmoothReflection) {
  const auto p = parse_path_data("M0 0 C0 10 10 10 10 0 S20 -10 20 0 c0 10 10 10 10 0 s10 -10 10 0");
  ASSERT_EQ(p[0].segments.size(), 4u);
  const auto& c = std::get<drawing::CubicSegment>(p[0].segments[0]);
  expect_near(drawing::point_at(p[0].segments[0], 0.5), {5, 7.5});  // (0 + 3*0 + 3*10 + 10)/8, (0 + 30 + 30 + 0)/8
  expect_near(c.p3, {10, 0});
  const auto& s = std::get<drawing::CubicSegment>(p[0].segments[1]);
  expect_near(s.p1, {10, -10});  // reflection of (10,10) about (10,0)
  expect_near(s.p3, {20, 0});
  const auto& rc = std::get<drawing::CubicSegment>(p[0].segments[2]);
  expect_near(rc.p1, {20, 10});
  expect_near(rc.p3, {30, 0});
  const auto& rs = std::get<drawing::CubicSegment>(p[0].segments[3]);
  expect_near(rs.p1, {30, -10});
  expect_near(rs.p2, {40, -10});
  expect_near(rs.p3, {40, 0});
}

TEST(SvgPath, SmoothCubicWithoutPreviousCubicUsesCurrentPoint) {
  const auto p = parse_path_data("M0 0 L10 0 S20 10 30 0");
  const auto& s = std::get<drawing::CubicSegment>(p[0].segments[1]);
  expect_near(s.p1, {10, 0});
}

TEST(SvgPath, QuadraticAndSmoothQuadratic) {
  const auto p = parse_path_data("M0 0 Q10 10 20 0 T40 0 q10 10 20 0 t20 0");
  ASSERT_EQ(p[0].segments.size(), 4u);
  // Quadratic midpoint: (P0 + 2 P1 + P2) / 4.
  expect_near(drawing::point_at(p[0].segments[0], 0.5), {10, 5});
  expect_near(drawing::point_at(p[0].segments[1], 0.5), {30, -5});  // reflected control (30,-10)
  expect_near(drawing::point_at(p[0].segments[2], 0.5), {50, 5});
  expect_near(drawing::point_at(p[0].segments[3], 0.5), {70, -5});
  expect_near(end_of(p[0].segments[3]), {80, 0});
}

TEST(SvgPath, SmoothQuadraticAfterCubicDoesNotReflect) {
  const auto p = parse_path_data("M0 0 C0 10 10 10 10 0 T30 0");
  expect_near(drawing::point_at(p[0].segments[1], 0.5), {15, 0});  // control = current point (10,0): (10 + 2*10 + 30)/4
}

TEST(SvgPath, CircularArcMatchesAnalyticPoints) {
  // Half circle of radius 10 centred at (10,0), from (0,0) to (20,0); sweep=1 goes through positive y (SVG).
  const auto p = parse_path_data("M0 0 A10 10 0 0 1 20 0");
  const auto& a = std::get<drawing::ArcSegment>(p[0].segments[0]);
  expect_near(a.centre, {10, 0});
  EXPECT_NEAR(std::fabs(a.delta_theta), std::numbers::pi, 1e-12);
  for (double t : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    const drawing::Vec2 q = drawing::point_at(p[0].segments[0], t);
    EXPECT_NEAR(std::hypot(q.x - 10, q.y), 10, 1e-9);
  }
  expect_near(drawing::point_at(p[0].segments[0], 0.5), {10, -10});  // positive angles from angle pi pass 3pi/2
}

TEST(SvgPath, ArcFlagsPickTheFourArcs) {
  // From (0,0) to (10,0) with radius 10: centres at (5, ±8.66); large arcs sweep 300 degrees.
  const double h = std::sqrt(75.0);
  struct Case {
    const char* d;
    double centre_y, sweep;
  } cases[] = {
      {"M0 0 A10 10 0 0 1 10 0", h, std::numbers::pi / 3},
      {"M0 0 A10 10 0 0 0 10 0", -h, -std::numbers::pi / 3},
      {"M0 0 A10 10 0 1 1 10 0", -h, 5 * std::numbers::pi / 3},
      {"M0 0 A10 10 0 1 0 10 0", h, -5 * std::numbers::pi / 3},
  };
  for (const Case& c : cases) {
    const auto paths = parse_path_data(c.d);
    const auto& a = std::get<drawing::ArcSegment>(paths[0].segments[0]);
    EXPECT_NEAR(a.centre.x, 5, 1e-9) << c.d;
    EXPECT_NEAR(a.centre.y, c.centre_y, 1e-9) << c.d;
    EXPECT_NEAR(a.delta_theta, c.sweep, 1e-9) << c.d;
    expect_near(end_of(paths[0].segments[0]), {10, 0}, 1e-9);
  }
}

TEST(SvgPath, RotatedEllipticalArcRelativeWithCompactFlags) {
  // Ellipse rx 20, ry 10 rotated 90 degrees: from its left vertex to its right vertex along the rotated axes.
  const auto p = parse_path_data("m0,0 a20,10 90 1020,0");  // flags "1" "0" written without separators
  const auto& a = std::get<drawing::ArcSegment>(p[0].segments[0]);
  EXPECT_NEAR(a.rx, 20, 1e-9);  // the chord is exactly the minor axis: no radius correction
  expect_near(end_of(p[0].segments[0]), {20, 0}, 1e-9);
  // Every point satisfies the rotated ellipse equation about the centre.
  for (double t : {0.1, 0.3, 0.6, 0.9}) {
    const drawing::Vec2 q = drawing::point_at(p[0].segments[0], t) - a.centre;
    const double u = std::cos(a.phi) * q.x + std::sin(a.phi) * q.y, v = -std::sin(a.phi) * q.x + std::cos(a.phi) * q.y;
    EXPECT_NEAR(u * u / (a.rx * a.rx) + v * v / (a.ry * a.ry), 1, 1e-9);
  }
}

TEST(SvgPath, ArcRadiiTooSmallAreScaledAndZeroRadiusIsALine) {
  const auto paths = parse_path_data("M0 0 A1 1 0 0 1 10 0");
  const auto& a = std::get<drawing::ArcSegment>(paths[0].segments[0]);
  EXPECT_NEAR(a.rx, 5, 1e-9);
  expect_near(a.centre, {5, 0});
  EXPECT_TRUE(std::holds_alternative<drawing::LineSegment>(parse_path_data("M0 0 A0 5 0 0 1 10 0")[0].segments[0]));
  EXPECT_TRUE(parse_path_data("M3 3 A5 5 0 0 1 3 3").empty());  // arc to the same point: omitted, nothing drawn
}

TEST(SvgPath, ClosePathAndSubpaths) {
  const auto p = parse_path_data("M0 0 H10 V10 Z m20 0 h5 v5 z L1 1");
  ASSERT_EQ(p.size(), 3u);
  EXPECT_TRUE(p[0].closed);
  ASSERT_EQ(p[0].segments.size(), 3u);  // closing line added
  expect_near(end_of(p[0].segments[2]), {0, 0});
  // After z the current point is the subpath start: m20 0 is relative to (0,0).
  expect_near(drawing::point_at(p[1].segments[0], 0), {20, 0});
  EXPECT_TRUE(p[1].closed);
  // A command after Z other than M starts a new open subpath at the last start point (20,0).
  EXPECT_FALSE(p[2].closed);
  expect_near(drawing::point_at(p[2].segments[0], 0), {20, 0});
  expect_near(end_of(p[2].segments[0]), {1, 1});
}

TEST(SvgPath, ClosePathAtStartPointAddsNoSegment) {
  const auto p = parse_path_data("M0 0 L10 0 L0 0 Z");
  EXPECT_EQ(p[0].segments.size(), 2u);
  EXPECT_TRUE(p[0].closed);
}

TEST(SvgPath, NumberGrammar) {
  const auto p = parse_path_data("M.5.5L-1e1-2E+0l+1,.5");
  expect_near(drawing::point_at(p[0].segments[0], 0), {0.5, 0.5});
  expect_near(end_of(p[0].segments[0]), {-10, -2});
  expect_near(end_of(p[0].segments[1]), {-9, -1.5});
  EXPECT_TRUE(parse_path_data("  ").empty());
  EXPECT_TRUE(parse_path_data("M1 1").empty());  // a lone moveto draws nothing
}

TEST(SvgPath, ErrorsNameTheByteOffset) {
  EXPECT_EQ(error_offset("L1 1"), 0u);           // must start with a moveto
  EXPECT_EQ(error_offset("M1 1 L2"), 7u);        // missing number at the end
  EXPECT_EQ(error_offset("M1 1 X2 2"), 5u);      // unknown command
  EXPECT_EQ(error_offset("M1 1 L2 x"), 8u);
  EXPECT_EQ(error_offset("M1 1 L2e 3"), 8u);     // exponent without digits
  EXPECT_EQ(error_offset("M0 0 A5 5 0 2 1 3 3"), 12u);  // bad flag
  EXPECT_EQ(error_offset("M1e13 0 L1 1"), 1u);   // out of range
  EXPECT_EQ(error_offset("M1 1 L. 2"), 6u);      // a lone dot
  EXPECT_EQ(error_offset("M0 0 L1 1,,2 2"), 10u);
}

}  // namespace
}  // namespace vepro::drawing
