// Resampling (GPB), concatenation (GCO's memory layout) and the accuracy metric e(j) of (3-25).
#include "amobs.h"
#include "segment_grid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vepro::amobs {

std::vector<Point> resample(const Polyline& curve, std::size_t count, double start_arclength) {
  if (count == 0) return {};
  if (curve.points.empty()) throw std::invalid_argument("resample: the curve has no points");
  if (!std::isfinite(start_arclength) || start_arclength < 0)
    throw std::invalid_argument("resample: start arc length must be a finite number >= 0");
  const auto& p = curve.points;
  const std::size_t segments = curve.closed ? p.size() : p.size() - 1;
  std::vector<double> at(segments + 1, 0.0);  // arc length at the start of each segment
  for (std::size_t i = 0; i < segments; ++i) {
    const Point a = p[i], b = p[(i + 1) % p.size()];
    at[i + 1] = at[i] + std::hypot(b.x - a.x, b.y - a.y);
  }
  const double length = at.back();
  if (length == 0) return std::vector<Point>(count, p.front());

  auto point_at = [&](double s) {
    const std::size_t i =
        std::min<std::size_t>(std::upper_bound(at.begin(), at.end(), s) - at.begin(), segments) - 1;
    const double span = at[i + 1] - at[i];
    const double t = span > 0 ? std::clamp((s - at[i]) / span, 0.0, 1.0) : 0.0;
    const Point a = p[i], b = p[(i + 1) % p.size()];
    return Point{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
  };
  std::vector<Point> out;
  out.reserve(count);
  if (curve.closed) {
    const double start = std::fmod(start_arclength, length);
    for (std::size_t i = 0; i < count; ++i) out.push_back(point_at(std::fmod(start + length * i / count, length)));
  } else {
    const double start = std::min(start_arclength, length);
    const double step = count > 1 ? (length - start) / (count - 1) : 0.0;
    for (std::size_t i = 0; i < count; ++i) out.push_back(point_at(std::min(start + step * i, length)));
  }
  return out;
}

Concatenation concatenate(std::span<const Polyline> curves) {
  Concatenation c;
  for (const Polyline& curve : curves) {
    c.starts.push_back(c.points.size());
    c.points.insert(c.points.end(), curve.points.begin(), curve.points.end());
  }
  return c;
}

Accuracy accuracy(std::span<const Polyline> base_sets, std::span<const Polyline> curves, double radius,
                  const Options& options) {
  const detail::SegmentGrid grid = detail::base_grid(base_sets, options);
  Accuracy a;
  double sum = 0, sum2 = 0;
  for (const Polyline& curve : curves)
    for (Point q : curve.points) {
      const double e = grid.nearest(q) - std::abs(radius);
      if (a.points == 0) a.min = a.max = e;
      a.min = std::min(a.min, e);
      a.max = std::max(a.max, e);
      sum += e;
      sum2 += e * e;
      ++a.points;
    }
  if (a.points > 0) {
    a.mean = sum / a.points;
    a.stddev = std::sqrt(std::max(0.0, sum2 / a.points - a.mean * a.mean));
  }
  return a;
}

}  // namespace vepro::amobs
