// Test helpers: Clipper 6's round offset of the same region, distances between curve sets, simple shapes.
#pragma once

#include "amobs/amobs.h"
#include "clipper_reference.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace vepro::amobs::test {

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
