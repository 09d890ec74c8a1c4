// Distances to walls and inside tests over base sets, on a uniform grid of edges (cells and rows of cells).
#include "geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vepro::jobs {

Box bounding_box(std::span<const BaseSet> sets) {
  Box b{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), std::numeric_limits<double>::lowest(),
        std::numeric_limits<double>::lowest()};
  for (const BaseSet& s : sets)
    for (const CountPoint& p : s.points)
      b.min_x = std::min<double>(b.min_x, p.x), b.max_x = std::max<double>(b.max_x, p.x),
      b.min_y = std::min<double>(b.min_y, p.y), b.max_y = std::max<double>(b.max_y, p.y);
  return b;
}

bool inside(const BaseSet& set, double x, double y) {
  bool in = false;
  const auto& p = set.points;
  for (std::size_t i = 0, j = p.size() - 1; i < p.size(); j = i++)
    if ((p[i].y > y) != (p[j].y > y) &&
        x < p[j].x + (y - p[j].y) * static_cast<double>(p[i].x - p[j].x) / (p[i].y - p[j].y))
      in = !in;
  return in;
}

namespace {
double point_segment_squared(double px, double py, double ax, double ay, double bx, double by) {
  const double dx = bx - ax, dy = by - ay, len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((px - ax) * dx + (py - ay) * dy) / len2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  const double ex = px - (ax + t * dx), ey = py - (ay + t * dy);
  return ex * ex + ey * ey;
}
double point_segment(double px, double py, double ax, double ay, double bx, double by) {
  return std::sqrt(point_segment_squared(px, py, ax, ay, bx, by));
}
double cross(double ax, double ay, double bx, double by, double cx, double cy) {
  return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
}
}  // namespace

double segment_distance(double ax, double ay, double bx, double by, double cx, double cy, double dx, double dy) {
  const double d1 = cross(ax, ay, bx, by, cx, cy), d2 = cross(ax, ay, bx, by, dx, dy);
  const double d3 = cross(cx, cy, dx, dy, ax, ay), d4 = cross(cx, cy, dx, dy, bx, by);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return 0;
  return std::min({point_segment(ax, ay, cx, cy, dx, dy), point_segment(bx, by, cx, cy, dx, dy),
                   point_segment(cx, cy, ax, ay, bx, by), point_segment(dx, dy, ax, ay, bx, by)});
}

Walls::Walls(std::span<const BaseSet> sets, double cell_counts) {
  for (const BaseSet& s : sets) {
    const auto& p = s.points;
    const std::size_t n = p.size();
    for (std::size_t i = 0; i + 1 < n || (s.closed && i < n && n > 2); ++i) {
      const CountPoint& a = p[i];
      const CountPoint& b = p[(i + 1) % n];
      if (a == b) continue;
      edges_.push_back({double(a.x), double(a.y), double(b.x), double(b.y)});
    }
  }
  if (edges_.empty()) return;
  const Box box = bounding_box(sets);
  min_x_ = box.min_x, min_y_ = box.min_y;
  const double extent = std::max({box.max_x - box.min_x, box.max_y - box.min_y, 1.0});
  // About as many cells as edges, never finer than needed for the distances asked.
  const double by_count = extent / std::clamp(std::sqrt(double(edges_.size())), 1.0, 1024.0);
  cell_ = std::max(cell_counts > 0 ? std::min(cell_counts, by_count) : by_count, 1.0);
  nx_ = static_cast<int>((box.max_x - box.min_x) / cell_) + 1;
  ny_ = static_cast<int>((box.max_y - box.min_y) / cell_) + 1;
  const auto cells = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  std::vector<std::uint32_t> count(cells + 1, 0), band_count(static_cast<std::size_t>(ny_) + 1, 0);
  auto range = [&](const Edge& e, int& cx0, int& cy0, int& cx1, int& cy1) {
    cx0 = static_cast<int>((std::min(e.ax, e.bx) - min_x_) / cell_), cx1 = static_cast<int>((std::max(e.ax, e.bx) - min_x_) / cell_);
    cy0 = static_cast<int>((std::min(e.ay, e.by) - min_y_) / cell_), cy1 = static_cast<int>((std::max(e.ay, e.by) - min_y_) / cell_);
  };
  for (const Edge& e : edges_) {
    int cx0, cy0, cx1, cy1;
    range(e, cx0, cy0, cx1, cy1);
    for (int y = cy0; y <= cy1; ++y) {
      ++band_count[static_cast<std::size_t>(y)];
      for (int x = cx0; x <= cx1; ++x) ++count[static_cast<std::size_t>(y) * nx_ + x];
    }
  }
  cell_start_.assign(cells + 1, 0);
  for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] = cell_start_[c] + count[c];
  band_start_.assign(static_cast<std::size_t>(ny_) + 1, 0);
  for (int y = 0; y < ny_; ++y) band_start_[y + 1] = band_start_[y] + band_count[y];
  cell_edges_.resize(cell_start_.back());
  band_edges_.resize(band_start_.back());
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1), band_fill(band_start_.begin(), band_start_.end() - 1);
  for (std::uint32_t k = 0; k < edges_.size(); ++k) {
    int cx0, cy0, cx1, cy1;
    range(edges_[k], cx0, cy0, cx1, cy1);
    for (int y = cy0; y <= cy1; ++y) {
      band_edges_[band_fill[y]++] = k;
      for (int x = cx0; x <= cx1; ++x) cell_edges_[fill[static_cast<std::size_t>(y) * nx_ + x]++] = k;
    }
  }
}

template <class Visit>
void Walls::visit_cells(double x0, double y0, double x1, double y1, Visit visit) const {
  const int cx0 = std::max(0, static_cast<int>(std::floor((x0 - min_x_) / cell_)));
  const int cy0 = std::max(0, static_cast<int>(std::floor((y0 - min_y_) / cell_)));
  const int cx1 = std::min(nx_ - 1, static_cast<int>(std::floor((x1 - min_x_) / cell_)));
  const int cy1 = std::min(ny_ - 1, static_cast<int>(std::floor((y1 - min_y_) / cell_)));
  for (int y = cy0; y <= cy1; ++y)
    for (int x = cx0; x <= cx1; ++x) {
      const std::size_t c = static_cast<std::size_t>(y) * nx_ + x;
      for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k)
        if (!visit(edges_[cell_edges_[k]])) return;
    }
}

bool Walls::any_closer(double x, double y, double distance) const {
  bool found = false;
  if (!(distance > 0)) return false;
  visit_cells(x - distance, y - distance, x + distance, y + distance, [&](const Edge& e) {
    found = point_segment_squared(x, y, e.ax, e.ay, e.bx, e.by) < distance * distance;
    return !found;
  });
  return found;
}

double Walls::clearance(double x, double y, double cap) const {
  double best = cap * cap;
  visit_cells(x - cap, y - cap, x + cap, y + cap, [&](const Edge& e) {
    best = std::min(best, point_segment_squared(x, y, e.ax, e.ay, e.bx, e.by));
    return best > 0;
  });
  return std::sqrt(best);
}

double Walls::segment_clearance(double ax, double ay, double bx, double by, double cap) const {
  double best = cap;
  visit_cells(std::min(ax, bx) - cap, std::min(ay, by) - cap, std::max(ax, bx) + cap, std::max(ay, by) + cap,
              [&](const Edge& e) {
                best = std::min(best, segment_distance(ax, ay, bx, by, e.ax, e.ay, e.bx, e.by));
                return best > 0;
              });
  return best;
}

bool Walls::inside(double x, double y) const {
  if (edges_.empty()) return false;
  const int band = static_cast<int>(std::floor((y - min_y_) / cell_));
  if (band < 0 || band >= ny_) return false;
  bool in = false;
  for (std::uint32_t k = band_start_[band]; k < band_start_[band + 1]; ++k) {
    const Edge& e = edges_[band_edges_[k]];
    if ((e.ay > y) != (e.by > y) && x < e.ax + (y - e.ay) * (e.bx - e.ax) / (e.by - e.ay)) in = !in;
  }
  return in;
}

}  // namespace vepro::jobs
