// Polyline flattening and constant arc-length resampling for the importer and the case generators.
#include "polyline.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vepro::drawing {
namespace {

double norm(Vec2 v) { return std::hypot(v.x, v.y); }

// Pieces for a uniform split of t whose chords stay within `tolerance` (bounded second derivative).
std::size_t pieces(const Segment& segment, double tolerance) {
  constexpr double kMaxPieces = 100000;  // geometry is finite and bounded relative to the tolerance
  double n = 1;
  if (const auto* c = std::get_if<CubicSegment>(&segment)) {
    const double curvature = 6 * std::max(norm(c->p0 - 2.0 * c->p1 + c->p2), norm(c->p1 - 2.0 * c->p2 + c->p3));
    n = std::ceil(std::sqrt(curvature / (8 * tolerance)));
  } else if (const auto* a = std::get_if<ArcSegment>(&segment)) {
    const double radius = std::max(a->rx, a->ry);
    const double max_step = tolerance >= radius ? 1.0 : 2 * std::acos(1 - tolerance / radius);
    n = std::ceil(std::fabs(a->delta_theta) / max_step);
  }
  return static_cast<std::size_t>(std::clamp(n, 1.0, kMaxPieces));
}

}  // namespace

Polyline flatten(const Subpath& subpath, double tolerance) {
  Polyline line;
  if (subpath.segments.empty()) return line;
  line.push_back(point_at(subpath.segments.front(), 0));
  for (const Segment& segment : subpath.segments) {
    const std::size_t n = pieces(segment, tolerance);
    for (std::size_t i = 1; i <= n; ++i) line.push_back(point_at(segment, static_cast<double>(i) / n));
  }
  return line;
}

double length(const Polyline& line) {
  double total = 0;
  for (std::size_t i = 1; i < line.size(); ++i) total += norm(line[i] - line[i - 1]);
  return total;
}

std::size_t point_count_for_step(double total, double step, bool closed) {
  const double intervals = std::max(1.0, std::round(total / step));
  return static_cast<std::size_t>(intervals) + (closed ? 0 : 1);
}

Polyline resample(const Polyline& line, std::size_t count, bool closed) {
  if (line.size() < 2 || count < (closed ? 1u : 2u)) throw std::invalid_argument("resample: too few points");
  const double total = length(line);
  const std::size_t intervals = closed ? count : count - 1;
  const double spacing = total / static_cast<double>(intervals);
  Polyline out;
  out.reserve(count);
  std::size_t segment = 1;
  double segment_start = 0;  // arc length at line[segment - 1]
  for (std::size_t k = 0; k < count; ++k) {
    const double target = (k + 1 == count && !closed) ? total : spacing * static_cast<double>(k);
    while (segment + 1 < line.size() && segment_start + norm(line[segment] - line[segment - 1]) < target) {
      segment_start += norm(line[segment] - line[segment - 1]);
      ++segment;
    }
    const Vec2 a = line[segment - 1], b = line[segment];
    const double piece = norm(b - a);
    const double t = piece > 0 ? std::clamp((target - segment_start) / piece, 0.0, 1.0) : 0.0;
    out.push_back(a + t * (b - a));
  }
  return out;
}

}  // namespace vepro::drawing
