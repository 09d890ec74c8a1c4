// Test helpers: Clipper 6's round offset of the same region, distances between curve sets, simple shapes.
#pragma once

#include "amobs/amobs.h"
#include "amobs/segment_grid.h"

#include <gtest/gtest.h>
#include <polyclipping/clipper.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace vepro::amobs::test {

// Clipper works on integers, so coordinates are scaled by 16 to keep its rounding (amplified where two offsets
// cross at a shallow angle) well below 1 count.
inline constexpr double kClipperScale = 16;

inline ClipperLib::Path clipper_path(const Polyline& s) {
  ClipperLib::Path path;
  for (Point p : s.points) path.push_back({std::llround(p.x * kClipperScale), std::llround(p.y * kClipperScale)});
  return path;
}

// Clipper's round offset of scaled paths with the given ends, back in counts as closed loops.
inline std::vector<Polyline> clipper_round(const ClipperLib::Paths& paths, ClipperLib::EndType ends, double radius) {
  ClipperLib::ClipperOffset offsetter(2.0, 0.2 * kClipperScale);
  offsetter.AddPaths(paths, ClipperLib::jtRound, ends);
  ClipperLib::Paths solution;
  offsetter.Execute(solution, radius * kClipperScale);
  std::vector<Polyline> out;
  for (const auto& path : solution) {
    Polyline c{{}, true};
    for (const auto& p : path) c.points.push_back({p.X / kClipperScale, p.Y / kClipperScale});
    out.push_back(c);
  }
  return out;
}

// Clipper's offset of the even-odd region of `sets` (all closed): simplified first, so that self-intersecting
// and nested inputs mean the same region as in the engine.
inline std::vector<Polyline> clipper_offset(const std::vector<Polyline>& sets, double radius) {
  ClipperLib::Paths paths;
  for (const Polyline& s : sets) paths.push_back(clipper_path(s));
  ClipperLib::SimplifyPolygons(paths, ClipperLib::pftEvenOdd);
  return clipper_round(paths, ClipperLib::etClosedPolygon, radius);
}

inline std::vector<detail::Segment> segments_of(const std::vector<Polyline>& curves) {
  std::vector<detail::Segment> segs;
  for (const Polyline& c : curves) {
    const std::size_t n = c.points.size();
    if (n == 1) segs.push_back({c.points[0], c.points[0], -1, false});
    for (std::size_t i = 0; i + 1 < n; ++i) segs.push_back({c.points[i], c.points[i + 1], -1, false});
    if (c.closed && n > 2) segs.push_back({c.points[n - 1], c.points[0], -1, false});
  }
  return segs;
}

// Largest distance from a point of `a` to the curves `b`.
inline double directed_hausdorff(const std::vector<Polyline>& a, const std::vector<Polyline>& b) {
  if (a.empty()) return 0;
  if (b.empty()) return INFINITY;
  const detail::SegmentGrid grid(segments_of(b), 256);
  double worst = 0;
  for (const Polyline& c : a)
    for (Point p : c.points) worst = std::max(worst, grid.nearest(p));
  return worst;
}

inline double hausdorff(const std::vector<Polyline>& a, const std::vector<Polyline>& b) {
  return std::max(directed_hausdorff(a, b), directed_hausdorff(b, a));
}

inline double signed_area(const Polyline& c) {
  double twice = 0;
  for (std::size_t i = 0, n = c.points.size(); i < n; ++i) {
    const Point p = c.points[i], q = c.points[(i + 1) % n];
    twice += p.x * q.y - p.y * q.x;
  }
  return twice / 2;
}

inline Polyline circle(double cx, double cy, double r, int n, bool ccw = true) {
  Polyline c{{}, true};
  for (int i = 0; i < n; ++i) {
    const double a = (ccw ? 1 : -1) * 2 * std::numbers::pi * i / n;
    c.points.push_back({std::round(cx + r * std::cos(a)), std::round(cy + r * std::sin(a))});
  }
  return c;
}

// The same curve with its coordinates rounded to whole counts, as imported drawings are.
inline Polyline rounded(Polyline c) {
  for (Point& p : c.points) p = {std::round(p.x), std::round(p.y)};
  return c;
}

inline Polyline rectangle(double x0, double y0, double x1, double y1) {
  return {{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, true};
}

inline Polyline random_star(std::mt19937& rng, int vertices, double r_min, double r_max, double cx = 0,
                            double cy = 0) {
  std::uniform_real_distribution<double> radius(r_min, r_max), jitter(-0.3, 0.3);
  Polyline c{{}, true};
  for (int i = 0; i < vertices; ++i) {
    const double a = 2 * std::numbers::pi * (i + jitter(rng)) / vertices, r = radius(rng);
    c.points.push_back({std::round(cx + r * std::cos(a)), std::round(cy + r * std::sin(a))});
  }
  return c;
}

// Same number of loops as Clipper, all closed, within 10 µm of its curves (symmetric Hausdorff).
inline void expect_matches_clipper(const std::vector<Polyline>& sets, double radius, const std::string& what) {
  const std::vector<Polyline> ours = offset(sets, radius);
  const std::vector<Polyline> reference = clipper_offset(sets, radius);
  EXPECT_EQ(ours.size(), reference.size()) << what << ", r = " << radius;
  for (const Polyline& c : ours) EXPECT_TRUE(c.closed) << what << ", r = " << radius;
  EXPECT_LE(hausdorff(ours, reference), 10.0) << what << ", r = " << radius;
}

}  // namespace vepro::amobs::test
