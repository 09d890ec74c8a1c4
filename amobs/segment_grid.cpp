// Uniform grid hash over the base segments (thesis §3.5: grid search, default 256x256).
#include "segment_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace vepro::amobs::detail {

double distance_squared(Point q, const Segment& s) {
  const double dx = s.b.x - s.a.x, dy = s.b.y - s.a.y;
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((q.x - s.a.x) * dx + (q.y - s.a.y) * dy) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const double ex = s.a.x + t * dx - q.x, ey = s.a.y + t * dy - q.y;
  return ex * ex + ey * ey;
}

SegmentGrid::SegmentGrid(std::vector<Segment> segments, int cells_per_side) : segments_(std::move(segments)) {
  if (segments_.size() >= std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument("too many base points for the grid hash");
  if (segments_.empty()) {
    cell_start_.assign(2, 0);
    return;
  }
  double x1 = -std::numeric_limits<double>::infinity(), y1 = x1;
  x0_ = y0_ = std::numeric_limits<double>::infinity();
  for (const Segment& s : segments_) {
    x0_ = std::min({x0_, s.a.x, s.b.x});
    y0_ = std::min({y0_, s.a.y, s.b.y});
    x1 = std::max({x1, s.a.x, s.b.x});
    y1 = std::max({y1, s.a.y, s.b.y});
  }
  const double extent = std::max(x1 - x0_, y1 - y0_);
  cell_ = extent > 0 ? extent / cells_per_side : 1.0;
  inverse_cell_ = 1 / cell_;
  nx_ = std::clamp(static_cast<int>(std::ceil((x1 - x0_) / cell_)), 1, cells_per_side);
  ny_ = std::clamp(static_cast<int>(std::ceil((y1 - y0_) / cell_)), 1, cells_per_side);

  // Every cell a segment passes through (row by row), so long segments do not flood their bounding box.
  const double slack = cell_ * 1e-9;
  auto for_each_cell = [&](const Segment& s, auto&& visit) {
    const int cx0 = column(std::min(s.a.x, s.b.x) - slack), cx1 = column(std::max(s.a.x, s.b.x) + slack);
    const int cy0 = row(std::min(s.a.y, s.b.y) - slack), cy1 = row(std::max(s.a.y, s.b.y) + slack);
    if (cx0 == cx1 && cy0 == cy1) {
      visit(cy0 * nx_ + cx0);  // the common case: a short segment inside one cell
      return;
    }
    for (int cy = cy0; cy <= cy1; ++cy) {
      double xlo = std::min(s.a.x, s.b.x), xhi = std::max(s.a.x, s.b.x);
      if (s.b.y != s.a.y) {
        const double band0 = y0_ + cy * cell_ - slack, band1 = y0_ + (cy + 1) * cell_ + slack;
        const double t0 = std::clamp((band0 - s.a.y) / (s.b.y - s.a.y), 0.0, 1.0);
        const double t1 = std::clamp((band1 - s.a.y) / (s.b.y - s.a.y), 0.0, 1.0);
        const double xa = s.a.x + t0 * (s.b.x - s.a.x), xb = s.a.x + t1 * (s.b.x - s.a.x);
        xlo = std::min(xa, xb);
        xhi = std::max(xa, xb);
      }
      for (int cx = column(xlo - slack), end = column(xhi + slack); cx <= end; ++cx) visit(cy * nx_ + cx);
    }
  };
  cell_start_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
  for (const Segment& s : segments_) for_each_cell(s, [&](int c) { ++cell_start_[c + 1]; });
  for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  entries_.resize(cell_start_.back());
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::uint32_t i = 0; i < segments_.size(); ++i)
    for_each_cell(segments_[i], [&](int c) { entries_[fill[c]++] = i; });
}

int SegmentGrid::column(double x) const {
  return static_cast<int>(std::clamp(std::floor((x - x0_) * inverse_cell_), 0.0, nx_ - 1.0));
}
int SegmentGrid::row(double y) const {
  return static_cast<int>(std::clamp(std::floor((y - y0_) * inverse_cell_), 0.0, ny_ - 1.0));
}

double SegmentGrid::cell_distance_squared(Point q, int cx, int cy) const {
  const double lx = x0_ + cx * cell_, ly = y0_ + cy * cell_;
  const double dx = std::max({lx - q.x, 0.0, q.x - (lx + cell_)});
  const double dy = std::max({ly - q.y, 0.0, q.y - (ly + cell_)});
  return dx * dx + dy * dy;
}

// Calls visit(cx, cy) for the cells of ring k around (qx, qy) (Chebyshev distance k) that lie in the grid; false
// when the ring lies wholly outside it, so no later ring can hold a cell either. Clipping keeps a query on a
// flat grid (one row: collinear base points) at its cells, not at (2k + 1)² candidates per ring.
template <class Visit>
bool SegmentGrid::ring(int qx, int qy, int k, Visit&& visit) const {
  if (qx - k < 0 && qx + k >= nx_ && qy - k < 0 && qy + k >= ny_) return false;
  const int x0 = std::max(qx - k, 0), x1 = std::min(qx + k, nx_ - 1);
  for (int cy : {qy - k, qy + k}) {
    if (cy < 0 || cy >= ny_) continue;
    for (int cx = x0; cx <= x1; ++cx)
      if (visit(cx, cy)) return true;
    if (k == 0) break;
  }
  const int y0 = std::max(qy - k + 1, 0), y1 = std::min(qy + k - 1, ny_ - 1);
  for (int cx : {qx - k, qx + k}) {
    if (cx < 0 || cx >= nx_) continue;
    for (int cy = y0; cy <= y1; ++cy)
      if (visit(cx, cy)) return true;
    if (k == 0) break;
  }
  return true;
}

bool SegmentGrid::any_within(Point q, double reach) const {
  if (reach <= 0 || segments_.empty()) return false;
  const double reach2 = reach * reach;
  // A reach of many cells can visit far more cells than there are segments (few base points, a large
  // radius): then every segment is tested directly. An empty cell costs a few times less than a distance.
  const double span = std::min(reach * inverse_cell_ * 2 + 3, static_cast<double>(std::max(nx_, ny_)));
  if (4 * static_cast<double>(segments_.size()) <= span * span)
    return std::any_of(segments_.begin(), segments_.end(),
                       [&](const Segment& s) { return distance_squared(q, s) < reach2; });
  auto hit = [&](int cx, int cy) {  // ring() visits only cells inside the grid
    const int c = cy * nx_ + cx;
    if (cell_start_[c] == cell_start_[c + 1] || cell_distance_squared(q, cx, cy) >= reach2) return false;
    for (std::uint32_t e = cell_start_[c]; e < cell_start_[c + 1]; ++e)
      if (distance_squared(q, segments_[entries_[e]]) < reach2) return true;
    return false;
  };
  // Nearest cells first: an interfering segment is usually close, and the search stops there.
  const int qx = column(q.x), qy = row(q.y);
  const int rings = std::min(static_cast<int>(std::ceil(reach * inverse_cell_)) + 1, std::max(nx_, ny_));
  bool found = false;
  for (int k = 0; k <= rings && !found; ++k)
    if (!ring(qx, qy, k, [&](int cx, int cy) { return found = hit(cx, cy); })) break;
  return found;
}

double SegmentGrid::nearest(Point q) const {
  double best2 = std::numeric_limits<double>::infinity();
  // Few segments: testing them all is cheaper than rings that may have to run across the whole grid.
  constexpr std::size_t kDirect = 64;
  if (segments_.size() <= kDirect) {
    for (const Segment& s : segments_) best2 = std::min(best2, distance_squared(q, s));
    return std::sqrt(best2);
  }
  auto visit = [&](int cx, int cy) {
    const int c = cy * nx_ + cx;
    if (cell_start_[c] == cell_start_[c + 1] || cell_distance_squared(q, cx, cy) >= best2) return false;
    for (std::uint32_t e = cell_start_[c]; e < cell_start_[c + 1]; ++e)
      best2 = std::min(best2, distance_squared(q, segments_[entries_[e]]));
    return false;
  };
  const int qx = column(q.x), qy = row(q.y);
  // Ring k holds the cells at Chebyshev distance k from q's (clamped) cell, all at least (k-1) cells away.
  for (int k = 0; k <= std::max(nx_, ny_); ++k) {
    const double bound = (k - 1) * cell_;
    if (bound > 0 && best2 <= bound * bound) break;
    if (!ring(qx, qy, k, visit)) break;
  }
  return std::sqrt(best2);
}

bool SegmentGrid::inside(Point q, std::int32_t except) const {
  if (segments_.empty() || q.y < y0_ || q.y > y0_ + ny_ * cell_) return false;
  // Horizontal ray to +x through q's row; a crossing counts only in the cell that holds it, once.
  bool in = false;
  const int cy = row(q.y);
  for (int cx = column(q.x); cx < nx_; ++cx) {
    const int c = cy * nx_ + cx;
    for (std::uint32_t e = cell_start_[c]; e < cell_start_[c + 1]; ++e) {
      const Segment& s = segments_[entries_[e]];
      if (!s.bounds_region || s.set == except || (s.a.y > q.y) == (s.b.y > q.y)) continue;
      const double x = s.a.x + (q.y - s.a.y) * (s.b.x - s.a.x) / (s.b.y - s.a.y);
      if (x > q.x && column(x) == cx) in = !in;
    }
  }
  return in;
}

}  // namespace vepro::amobs::detail
