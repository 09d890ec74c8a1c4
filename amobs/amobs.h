// AMOBS curve-offset engine: whole, ordered offset curves of sampled base curves (thesis ch. 3), resampling and e(j).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace vepro::amobs {

struct Point {
  double x, y;
};

// A base set or an offset curve. A closed polyline does not repeat its first point at the end.
struct Polyline {
  std::vector<Point> points;
  bool closed = true;
};

struct Options {
  double tolerance = 1.0;  // ε in counts: arc chords stay within ε/4 of the circle; offset points closer than
                           // |r| - min(ε, |r|/2) to a base curve are invalid (tool interference)
  int grid = 256;          // at most this many cells per side of the grid hash over the base segments (~√n used)
};

// Offset curves at signed distance `radius` from all base sets together (docs/design/amobs.md, "Side convention"):
// radius > 0 is the outside of the material region, radius < 0 its inside; the region is the even-odd
// interior of all closed sets, so an island inside an outer boundary is a hole whatever the point order;
// exact duplicate sets count once (the same drill point twice is one hole).
// For open sets radius > 0 is the right-hand side of the travel direction. Closed results are oriented like
// the base set they derive from and start next to its first point; open ones follow its travel direction.
// Results are ordered by base set, then by where they begin along its offset. Empty when nothing remains;
// radius == 0 returns the cleaned base sets.
// Throws std::invalid_argument for a non-finite coordinate or radius, or a tolerance/grid out of range.
std::vector<Polyline> offset(std::span<const Polyline> base_sets, double radius, const Options& options = {});

// `count` points uniformly spaced in arc length, the first at `start_arclength` along the curve (wrapping
// around a closed curve; on an open curve the last point is its end). This is GPB's resampling.
// Throws std::invalid_argument for an empty curve with count > 0 or a non-finite or negative start.
std::vector<Point> resample(const Polyline& curve, std::size_t count, double start_arclength = 0.0);

// All curves' points back to back, as GCO leaves them in memory: starts[i] is the index of curve i's first
// point (what GCO puts in C(1)).
struct Concatenation {
  std::vector<Point> points;
  std::vector<std::size_t> starts;
};
Concatenation concatenate(std::span<const Polyline> curves);

// The thesis' accuracy metric (3-25): e(j) = (distance of offset point j to the base curves) - |r|,
// over every point of every curve. Negative means overcut. The reference is the base polylines themselves
// (exact distance to their segments; where closed sets touch or overlap, to the boundary of their region: an edge
// two sets share lies inside it), see docs/design/amobs.md.
struct Accuracy {
  std::size_t points = 0;
  double min = 0, max = 0, mean = 0, stddev = 0;
};
Accuracy accuracy(std::span<const Polyline> base_sets, std::span<const Polyline> curves, double radius,
                  const Options& options = {});

}  // namespace vepro::amobs
