// DXF curve flattening: arcs and ellipses by a uniform angle step bounded by the tolerance, NURBS by de Boor's
// algorithm in homogeneous coordinates with adaptive subdivision of each knot span.
#include "dxf_geometry.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vepro::drawing::dxf {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMaxPieces = 1'000'000;  // one curve; the importer's point budget bounds the whole drawing

double norm(Vec2 v) { return std::hypot(v.x, v.y); }

// Pieces of a uniform angle split of `sweep` on a circle of `radius` whose chords stay within `tolerance`.
std::size_t pieces(double radius, double sweep, double tolerance) {
  const double max_step = tolerance >= radius ? kPi / 2 : 2 * std::acos(1 - tolerance / radius);
  const double n = std::ceil(std::fabs(sweep) / std::min(max_step, kPi / 2));
  return static_cast<std::size_t>(std::clamp(n, 1.0, kMaxPieces));
}

double distance_to_chord(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double len = norm(ab);
  if (len == 0) return norm(p - a);
  return std::fabs(ab.x * (p.y - a.y) - ab.y * (p.x - a.x)) / len;
}

// de Boor in homogeneous coordinates: the point at t in knot span k (knots[k] <= t <= knots[k+1]).
Vec2 de_boor(const Nurbs& s, std::size_t k, double t) {
  const std::size_t p = s.degree;
  double x[16], y[16], w[16];  // degree <= 15 (nurbs_problem)
  for (std::size_t j = 0; j <= p; ++j) {
    const std::size_t i = j + k - p;
    w[j] = s.weights[i], x[j] = s.points[i].x * w[j], y[j] = s.points[i].y * w[j];
  }
  for (std::size_t r = 1; r <= p; ++r)
    for (std::size_t j = p; j >= r; --j) {
      const std::size_t i = j + k - p;
      const double span = s.knots[i + p - r + 1] - s.knots[i];
      const double a = span > 0 ? (t - s.knots[i]) / span : 0;
      x[j] = (1 - a) * x[j - 1] + a * x[j], y[j] = (1 - a) * y[j - 1] + a * y[j], w[j] = (1 - a) * w[j - 1] + a * w[j];
    }
  return {x[p] / w[p], y[p] / w[p]};
}

}  // namespace

Polyline arc_points(Vec2 centre, double radius, double start, double sweep, double tolerance) {
  const std::size_t n = pieces(radius, sweep, tolerance);
  Polyline line;
  line.reserve(n + 1);
  for (std::size_t i = 0; i <= n; ++i) {
    const double a = start + sweep * static_cast<double>(i) / static_cast<double>(n);
    line.push_back({centre.x + radius * std::cos(a), centre.y + radius * std::sin(a)});
  }
  return line;
}

Polyline ellipse_points(Vec2 centre, Vec2 major, Vec2 minor, double t0, double t1, double tolerance) {
  // A uniform parameter step bounded as for the circle of the larger semi-axis keeps the chords within tolerance.
  const std::size_t n = pieces(std::max(norm(major), norm(minor)), t1 - t0, tolerance);
  Polyline line;
  line.reserve(n + 1);
  for (std::size_t i = 0; i <= n; ++i) {
    const double t = t0 + (t1 - t0) * static_cast<double>(i) / static_cast<double>(n);
    line.push_back(centre + std::cos(t) * major + std::sin(t) * minor);
  }
  return line;
}

void append_bulge(Polyline& line, Vec2 to, double bulge, double tolerance) {
  const Vec2 from = line.back();
  const Vec2 chord = to - from;
  const double length = norm(chord);
  if (bulge == 0 || length == 0 || !std::isfinite(bulge)) {
    line.push_back(to);
    return;
  }
  // The centre lies on the chord's perpendicular bisector, (1 - b^2) / (4 b) chord lengths to its left.
  const Vec2 mid = 0.5 * (from + to);
  const Vec2 left{-chord.y, chord.x};
  const Vec2 centre = mid + (1 - bulge * bulge) / (4 * bulge) * left;
  const double sweep = 4 * std::atan(bulge);
  const double radius = norm(from - centre);
  const double start = std::atan2(from.y - centre.y, from.x - centre.x);
  Polyline arc = arc_points(centre, radius, start, sweep, tolerance);
  arc.back() = to;  // exact end, so chained entities meet where the file says
  line.insert(line.end(), arc.begin() + 1, arc.end());
}

std::string nurbs_problem(const Nurbs& s) {
  if (s.degree < 1 || s.degree > 15) return "degree " + std::to_string(s.degree) + " (1 to 15 are read)";
  if (s.points.size() < s.degree + 1)
    return std::to_string(s.points.size()) + " control points for degree " + std::to_string(s.degree) + " (at least " +
           std::to_string(s.degree + 1) + ")";
  if (s.knots.size() != s.points.size() + s.degree + 1)
    return std::to_string(s.knots.size()) + " knots for " + std::to_string(s.points.size()) + " control points of degree " +
           std::to_string(s.degree) + " (expected " + std::to_string(s.points.size() + s.degree + 1) + ")";
  if (s.weights.size() != s.points.size()) return "a weight count different from the control point count";
  for (std::size_t i = 0; i < s.knots.size(); ++i) {
    if (!std::isfinite(s.knots[i])) return "a knot that is not a finite number";
    if (i > 0 && s.knots[i] < s.knots[i - 1]) return "decreasing knots";
  }
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    if (!std::isfinite(s.points[i].x) || !std::isfinite(s.points[i].y)) return "a control point that is not finite";
    if (!(s.weights[i] > 0) || !std::isfinite(s.weights[i])) return "a weight that is not positive";
  }
  if (!(s.knots[s.points.size()] > s.knots[s.degree])) return "an empty parameter domain (its knots are all equal)";
  return {};
}

Polyline nurbs_points(const Nurbs& s, double tolerance, std::size_t max_points) {
  struct Sample {
    double t;
    Vec2 p;
  };
  Polyline line;
  const std::size_t last_span = s.points.size() - 1;
  for (std::size_t k = s.degree; k <= last_span; ++k) {
    const double a = s.knots[k], b = s.knots[k + 1];
    if (!(b > a)) continue;
    // Four uniform pieces per span first (a span of degree 3 has at most one inflection), then halving.
    std::vector<Sample> todo;  // stack, the next piece's end on top
    constexpr int kStart = 4;
    for (int i = kStart; i >= 0; --i) {
      const double t = a + (b - a) * i / kStart;
      todo.push_back({t, de_boor(s, k, t)});
    }
    if (line.empty()) line.push_back(todo.back().p);
    Sample from = todo.back();
    todo.pop_back();
    while (!todo.empty()) {
      const Sample to = todo.back();
      const double tm = 0.5 * (from.t + to.t);
      const Vec2 mid = de_boor(s, k, tm);
      const bool flat = distance_to_chord(mid, from.p, to.p) <= tolerance &&
                        distance_to_chord(de_boor(s, k, 0.5 * (from.t + tm)), from.p, to.p) <= tolerance &&
                        distance_to_chord(de_boor(s, k, 0.5 * (tm + to.t)), from.p, to.p) <= tolerance;
      if (!flat && to.t - from.t > (b - a) * 1e-9) {
        todo.push_back({tm, mid});
        continue;
      }
      line.push_back(to.p);
      if (line.size() > max_points) throw std::length_error("flattens to more than " + std::to_string(max_points) + " points");
      from = to;
      todo.pop_back();
    }
  }
  return line;
}

}  // namespace vepro::drawing::dxf
