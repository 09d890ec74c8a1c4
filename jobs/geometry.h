// Plane geometry the job planner and the stream check share: distances to walls and inside tests over base sets.
#pragma once

#include "cases/pocketing.h"
#include "drawing/svg_import.h"

#include <cstdint>
#include <span>
#include <vector>

namespace vepro::jobs {

using drawing::BaseSet;
using drawing::CountPoint;

struct Box {
  double min_x = 0, min_y = 0, max_x = 0, max_y = 0;
};
Box bounding_box(std::span<const BaseSet> sets);

// Twice the signed area (counts²): positive when counter-clockwise with y up (the cases' own).
using cases::twice_signed_area;

// Even-odd inside test of one closed set (ray casting).
bool inside(const BaseSet& set, double x, double y);

// Distance between segments ab and cd (0 when they cross).
double segment_distance(double ax, double ay, double bx, double by, double cx, double cy, double dx, double dy);

// The walls of a drawing (every edge of every set, closing edges included) in a uniform grid, for the two
// questions a tool path asks of them: how close does a point (or a straight move) come to a wall, and is a
// point inside the material region (even-odd over all closed sets).
class Walls {
 public:
  explicit Walls(std::span<const BaseSet> sets, double cell_counts = 0);
  // True when some wall lies closer than `distance` to the point.
  bool any_closer(double x, double y, double distance) const;
  // Distance from the point to the nearest wall, capped at `cap` (the search only looks that far).
  double clearance(double x, double y, double cap) const;
  // Distance from the segment to the nearest wall, capped at `cap` (the search only looks that far).
  double segment_clearance(double ax, double ay, double bx, double by, double cap) const;
  bool inside(double x, double y) const;
  bool empty() const { return edges_.empty(); }

 private:
  struct Edge {
    double ax, ay, bx, by;
  };
  template <class Visit>
  void visit_cells(double x0, double y0, double x1, double y1, Visit visit) const;

  std::vector<Edge> edges_;
  double min_x_ = 0, min_y_ = 0, cell_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<std::uint32_t> cell_start_, cell_edges_;  // CSR: edges overlapping each cell
  std::vector<std::uint32_t> band_start_, band_edges_;  // CSR: edges overlapping each row of cells
};

}  // namespace vepro::jobs
