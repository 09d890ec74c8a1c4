// Uniform grid hash over the base segments: interference (distance) queries and even-odd ray casts in O(cells).
#pragma once

#include "amobs.h"

#include <cstdint>
#include <span>
#include <vector>

namespace vepro::amobs::detail {

struct Segment {
  Point a, b;
  std::int32_t set;    // which base set it belongs to
  bool bounds_region;  // part of a closed set, so it counts for the even-odd interior
};

double distance_squared(Point q, const Segment& s);

class SegmentGrid {
 public:
  // `cells_per_side` cells along the longer side of the segments' bounding box, square cells.
  SegmentGrid(std::vector<Segment> segments, int cells_per_side);

  // True when some segment passes strictly closer than `reach` to q.
  bool any_within(Point q, double reach) const;
  // Distance from q to the nearest segment (infinity when there are none).
  double nearest(Point q) const;
  // Even-odd: is q inside the region bounded by the closed sets' segments (ignoring set `except`)?
  bool inside(Point q, std::int32_t except = -1) const;

 private:
  int column(double x) const;
  int row(double y) const;
  double cell_distance_squared(Point q, int cx, int cy) const;
  template <class Visit>
  bool ring(int qx, int qy, int k, Visit&& visit) const;

  std::vector<Segment> segments_;
  double x0_ = 0, y0_ = 0, cell_ = 1, inverse_cell_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<std::uint32_t> cell_start_;  // CSR: cell c holds entries_[cell_start_[c] .. cell_start_[c+1])
  std::vector<std::uint32_t> entries_;
};

// The grid over every segment of the (cleaned) base sets; defined with the offset engine, which owns cleaning.
SegmentGrid base_grid(std::span<const Polyline> base_sets, const Options& options);

}  // namespace vepro::amobs::detail
