// Club- and Doodle-like test curves: a parametric curve, fitted to its box, resampled uniformly in arc length.
#include "shapes.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace vepro::amobs::shapes {
namespace {

// Samples f(t), t in [0, 2π), densely, scales it into width x height (counts) centred on the origin and
// resamples it to `points` points equally spaced along the curve.
template <class F>
Polyline fitted(F f, std::size_t points, double width, double height, bool keep_aspect) {
  const std::size_t dense = std::max<std::size_t>(16 * points, 65536);
  Polyline curve{{}, true};
  curve.points.reserve(dense);
  for (std::size_t i = 0; i < dense; ++i) curve.points.push_back(f(2 * std::numbers::pi * i / dense));
  double x0 = curve.points[0].x, x1 = x0, y0 = curve.points[0].y, y1 = y0;
  for (Point p : curve.points) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  double sx = width / (x1 - x0), sy = height / (y1 - y0);
  if (keep_aspect) sx = sy = std::min(sx, sy);
  for (Point& p : curve.points) p = {(p.x - (x0 + x1) / 2) * sx, (p.y - (y0 + y1) / 2) * sy};
  return {resample(curve, points, 0.0), true};
}

}  // namespace

Polyline club(std::size_t points) {
  return fitted(
      [](double t) {
        const double r = 1 + 0.35 * std::cos(3 * t) + 0.16 * std::cos(15 * t);
        return Point{r * std::cos(t + std::numbers::pi / 2), r * std::sin(t + std::numbers::pi / 2)};
      },
      points, 100000, 100000, true);
}

Polyline doodle(std::size_t points) {
  return fitted(
      [](double t) {
        return Point{std::sin(3 * t) + 0.28 * std::sin(11 * t), std::sin(2 * t + 0.4) + 0.28 * std::cos(11 * t)};
      },
      points, 100000, 60000, false);
}

}  // namespace vepro::amobs::shapes
