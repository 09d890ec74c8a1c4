// Clipper 6's round offset of the same region and distances between curve sets, without GoogleTest: shared by
// the tests and the differential fuzz target (fuzz/amobs/fuzz_staircase.cpp).
#pragma once

#include "amobs/amobs.h"
#include "amobs/segment_grid.h"

#include <polyclipping/clipper.hpp>

#include <algorithm>
#include <cmath>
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

}  // namespace vepro::amobs::test
