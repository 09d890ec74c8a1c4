// The AMOBS engine's stages (amobs/offset/*.cpp) and the types they hand on: cleaned base sets, raw offset
// loops, their crossings. offset() in amobs/offset.cpp runs them in order (docs/design/amobs.md, "Method").
#pragma once

#include "amobs/amobs.h"
#include "amobs/segment_grid.h"
#include "amobs/segment_tree.h"

#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace vepro::amobs::detail {


// Which side of its base set a raw offset point lies on. Closed sets decide by the material region,
// open sets by travel direction; kCap marks the half circles around an open set's ends.
enum class Side : std::uint8_t { kClosed, kRight, kLeft, kCap };

struct BaseSet {
  int index;  // position in the caller's span
  std::vector<Point> points;
  bool closed;
  bool reversed = false;  // an open set turning clockwise, walked backwards so that its right side is outer
  bool touches = false;   // shares a vertex with another closed set (regularize), so both its raw loops are built
};

// One raw offset loop: the right-hand offset of a cyclic path, before any trimming. Every loop runs with its
// base curve on its left, so the valid pieces of all loops link consistently at their intersections.
struct RawLoop {
  int set;
  std::vector<Point> points;
  std::vector<Side> sides;
  int twin = -1;                 // another set whose identical raw loop was merged into this one (merge_coincident)
  std::vector<Side> twin_sides;  // and its side at each of this loop's points
  // Per segment (point k to k + 1): wholly closer than the reach to the base, so it holds no boundary point
  // (mark_dead). Dead segments are not intersected; a piece that holds one is invalid without a probe.
  std::vector<std::uint8_t> dead;
};

inline Point operator-(Point a, Point b) { return {a.x - b.x, a.y - b.y}; }
inline Point operator+(Point a, Point b) { return {a.x + b.x, a.y + b.y}; }
inline Point operator*(double s, Point a) { return {s * a.x, s * a.y}; }
inline double cross(Point a, Point b) { return a.x * b.y - a.y * b.x; }
inline double dot(Point a, Point b) { return a.x * b.x + a.y * b.y; }
inline bool operator==(Point a, Point b) { return a.x == b.x && a.y == b.y; }
inline Point unit(Point a) { return (1 / std::sqrt(dot(a, a))) * a; }
inline Point right_normal(Point d) { return {d.y, -d.x}; }

inline double signed_area(const std::vector<Point>& pts) {
  double twice = 0;
  for (std::size_t i = 0, n = pts.size(); i < n; ++i) twice += cross(pts[i], pts[(i + 1) % n]);
  return twice / 2;
}

// Exact predicates on the raw loops (sweep.cpp, winding.cpp). Raw points lie on a grid of 2^-20 counts
// (raw_loops.cpp snaps them), so within |coordinate| < 2^31 counts they are integers of 51 bits in grid units,
// and orientations of them, of dyadic points between them (scaled by 2^k, k <= kMaxDyadic) and of their shifts
// below are exact in 128-bit integers.
inline constexpr double kRawGrid = 1048576.0;
inline constexpr int kMaxDyadic = 10;
inline Point snapped(Point p) { return {std::nearbyint(p.x * kRawGrid) / kRawGrid, std::nearbyint(p.y * kRawGrid) / kRawGrid}; }
inline bool exact_range(Point p) { return std::abs(p.x) < 2147483648.0 && std::abs(p.y) < 2147483648.0; }
__extension__ typedef __int128 Wide;  // GCC and Clang
struct Fixed {
  Wide x, y;
};
// A raw point in grid units, times 2^k.
inline Fixed fixed(Point p, int k = 0) {
  return {static_cast<Wide>(std::llround(p.x * kRawGrid)) << k, static_cast<Wide>(std::llround(p.y * kRawGrid)) << k};
}

// Simulation of simplicity: vertex v of loop l is read as shifted by vertex_shift(l, v) · (ε2, ε1), ε2 ≪ ε1
// infinitesimal; one shift for each vertex, so every orientation below is that of one perturbed configuration.
// Loops differ in the leading term: loop l lies l · 2^26 shifts away. Shifts are integers (times 2^k for a
// dyadic point between two vertices).
inline std::int64_t vertex_shift(std::uint32_t loop, std::uint32_t vertex) {
  return static_cast<std::int64_t>(loop) * 67108864 + vertex;
}
// Is c left of ab once every point is shifted by its s? The perturbed orientation is
// o + ε1 (γ Bx − β Cx) + ε2 (β Cy − γ By), B = b − a, C = c − a, β = sb − sa, γ = sc − sa; a configuration
// degenerate even then (collinear points whose shifts follow their positions) reads as left.
inline bool left_exact(Fixed a, Wide sa, Fixed b, Wide sb, Fixed c, Wide sc) {
  const Wide bx = b.x - a.x, by = b.y - a.y, cx = c.x - a.x, cy = c.y - a.y;
  const Wide o = bx * cy - by * cx;
  if (o != 0) return o > 0;
  const Wide beta = sb - sa, gamma = sc - sa;
  const Wide e1 = gamma * bx - beta * cx;
  if (e1 != 0) return e1 > 0;
  return beta * cy - gamma * by >= 0;
}
// The same where the coordinates exceed the exact range: doubles, a zero read by the same shifts.
inline bool left_rounded(Point a, double sa, Point b, double sb, Point c, double sc) {
  const double bx = b.x - a.x, by = b.y - a.y, cx = c.x - a.x, cy = c.y - a.y;
  const double o = bx * cy - by * cx;
  if (o != 0) return o > 0;
  const double beta = sb - sa, gamma = sc - sa;
  const double e1 = gamma * bx - beta * cx;
  if (e1 != 0) return e1 > 0;
  return beta * cy - gamma * by >= 0;
}

inline bool lex_less(Point a, Point b) { return a.x < b.x || (a.x == b.x && a.y < b.y); }

// Which raw loops of a closed set are built: its right side (walking its points in order) and/or its left.
enum Sides : std::uint8_t { kRightSide = 1, kLeftSide = 2, kBothSides = 3 };

struct Port {
  std::uint32_t loop, seg;
  double t;
  // How t moves under the shift of left_of, in ε1 and ε2: it orders crossings at the same t (a vertex of one
  // loop on collinear chords of two others, as drill holes in a row give).
  double dt1 = 0, dt2 = 0;
};

struct Event {
  Point at;
  Port port[2];
  int entering;  // the port whose incoming piece lies outside the other loop's left side: at a valid crossing
                 // the curve arrives on it and leaves on the other port
};

// ---- clean.cpp: step 1 ----
std::vector<BaseSet> clean(std::span<const Polyline> sets);  // validated, without repeats and duplicate sets
void drop_duplicates(std::vector<BaseSet>& sets);
std::vector<Point> denoised(const std::vector<Point>& points, bool closed, double tolerance);
bool collinear(const std::vector<Point>& pts);
std::vector<Point> slot_of(const std::vector<Point>& pts);
// Stretches a set runs back over become slots of that set. True when some sets touched and were rebuilt.
bool regularize(std::vector<BaseSet>& sets);
bool in_contact(const std::vector<BaseSet>& sets);  // would regularize() rebuild them?
double length_of(const std::vector<Point>& points, bool closed);

// ---- raw_loops.cpp: step 2 ----
std::vector<Sides> sides_needed(const std::vector<BaseSet>& sets, const SegmentGrid& grid, double radius);
std::vector<RawLoop> raw_loops(const std::vector<BaseSet>& sets, const std::vector<Sides>& sides, double radius,
                               double sagitta, const SegmentTree& tree, double reach);
void mark_dead(std::vector<RawLoop>& loops, const SegmentTree& tree, double reach);

// ---- sweep.cpp: step 3 ----
std::vector<Event> intersections(const std::vector<RawLoop>& loops);

// ---- winding.cpp: step 4's exact decision, where it applies ----
// One side per set, the outward offset of R (the material for r > 0, its complement for r < 0), when every set
// is closed, none is a slot and none crosses another (rings from regularize meet only at vertices); else none.
std::optional<std::vector<Sides>> winding_sides(const std::vector<BaseSet>& sets, const SegmentGrid& grid,
                                                double radius, bool regularized);
// Winding numbers of all raw loops (plus 1 when R is unbounded) along rays towards +x, over bands of rows.
class WindingIndex {
 public:
  WindingIndex(const std::vector<RawLoop>& loops, bool unbounded);
  bool exact() const { return exact_; }  // every raw point within the exact predicates' range
  // Just right of segment `seg` of `loop` at t = j / 2^k (0 < j < 2^k, k <= kMaxDyadic).
  int right_of(std::uint32_t loop, std::uint32_t seg, std::int64_t j, int k) const;

 private:
  int row(double y) const;
  const std::vector<RawLoop>& loops_;
  int outside_;
  bool exact_ = true;
  void build() const;
  std::size_t count_ = 0;
  double y0_ = 0, height_ = 0;
  struct Ref {
    std::uint32_t loop, seg;
  };
  // Built at the first count (a const query of an index local to one offset call).
  mutable int rows_ = 0;
  mutable double inverse_ = 0;
  mutable std::vector<std::uint32_t> band_start_;  // band r holds refs_[band_start_[r] .. band_start_[r + 1])
  mutable std::vector<Ref> refs_;
};

// ---- link.cpp: steps 4 to 6 ----
// With `winding`, a piece is valid when the winding number right of it is 0; without, by distance probes.
std::vector<Polyline> linked_curves(const std::vector<BaseSet>& sets, const std::vector<RawLoop>& loops,
                                    const std::vector<Event>& events, const SegmentGrid& grid,
                                    const SegmentTree& tree, double radius, double tolerance, double reach,
                                    const WindingIndex* winding = nullptr);

// ---- check.cpp: the last check ----
std::vector<Segment> segments_of(const std::vector<BaseSet>& sets);
std::vector<Polyline> without_interference(std::vector<Polyline> curves, const SegmentTree& tree, double reach);
std::vector<Polyline> without_strays(std::vector<Polyline> curves, const SegmentTree& tree, double beyond);

}  // namespace vepro::amobs::detail
