// SVG path data (the `d` attribute): parsed into subpaths of lines, cubic Beziers and elliptical arcs.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace vepro::drawing {

struct Vec2 {
  double x = 0, y = 0;
};
inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }

struct LineSegment {
  Vec2 from, to;
};
// Quadratic Beziers are stored as their exact cubic equivalent.
struct CubicSegment {
  Vec2 p0, p1, p2, p3;
};
// Centre parameterisation (SVG 1.1 appendix F.6.5): point(t) = centre + R(phi) * (rx cos t, ry sin t).
struct ArcSegment {
  Vec2 centre;
  double rx, ry, phi;          // radii after out-of-range correction, x-axis rotation in radians
  double theta1, delta_theta;  // start angle and signed sweep, radians
};
using Segment = std::variant<LineSegment, CubicSegment, ArcSegment>;

struct Subpath {
  std::vector<Segment> segments;
  bool closed = false;      // ended by Z/z; the closing line (if not zero-length) is the last segment
  std::size_t offset = 0;   // byte offset of the subpath's moveto in the d attribute
};

// Malformed path data: `offset` is the byte offset within the d attribute where parsing stopped.
struct PathSyntaxError : std::runtime_error {
  PathSyntaxError(std::size_t offset, const std::string& what) : std::runtime_error(what), offset(offset) {}
  std::size_t offset;
};

// Parses path data per SVG 1.1 §8.3 (M L H V C S Q T A Z, absolute and relative, implicit repeats).
// Subpaths without any drawing command (a lone moveto) are dropped: they draw nothing.
// Throws PathSyntaxError; numbers beyond ±1e12 or non-finite are rejected so later geometry stays finite.
std::vector<Subpath> parse_path_data(std::string_view d);

// Point at parameter t in [0,1] of a segment.
Vec2 point_at(const Segment& segment, double t);

}  // namespace vepro::drawing
