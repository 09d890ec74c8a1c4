// Step 4's robust decision where every set is closed and none crosses another: the winding number of all raw
// loops just right of a piece (docs/design/amobs.md, Method 4). The raw loops of R's outward offset wind at least once
// round every point of R ⊕ D(r) and nowhere else, so a piece is on the boundary exactly when that number is 0.
#include "stages.h"

#include <algorithm>
#include <cmath>

namespace vepro::amobs::detail {

std::optional<std::vector<Sides>> winding_sides(const std::vector<BaseSet>& sets, const SegmentGrid& grid,
                                                double radius, bool regularized) {
  std::vector<RawLoop> closed;
  for (std::size_t s = 0; s < sets.size(); ++s) {
    if (!sets[s].closed || sets[s].points.size() < 3 || collinear(sets[s].points)) return std::nullopt;
    closed.push_back({static_cast<int>(s), sets[s].points, {}, -1, {}, {}});
  }
  // Crossing sets change the side their material lies on along the way; regularized rings meet only at
  // vertices, which the shifted copies may read as crossings, so they are not asked.
  if (!regularized && !intersections(closed).empty()) return std::nullopt;
  std::vector<Sides> sides(sets.size());
  for (std::size_t s = 0; s < sets.size(); ++s) {
    // The material lies left of the set when its inside (counter-clockwise) or its outside (clockwise) is
    // material, which the other sets decide by parity at the middle of its first edge (as in sides_needed;
    // regularized rings are turned like the sets they come from, so they ask too).
    const Point probe = 0.5 * (sets[s].points[0] + sets[s].points[1]);
    const bool left_is_material =
        (signed_area(sets[s].points) > 0) != grid.inside(probe, static_cast<std::int32_t>(s));
    // R, the region grown by |r|, is the material for r > 0 and its complement for r < 0; the raw loop on the
    // side away from R is its outward offset.
    sides[s] = left_is_material == (radius > 0) ? kRightSide : kLeftSide;
  }
  return sides;
}

WindingIndex::WindingIndex(const std::vector<RawLoop>& loops, bool unbounded)
    : loops_(loops), outside_(unbounded ? 1 : 0) {
  double y0 = INFINITY, y1 = -INFINITY;
  std::size_t count = 0;
  for (const RawLoop& l : loops)
    for (Point p : l.points) {
      y0 = std::min(y0, p.y), y1 = std::max(y1, p.y), ++count;
      exact_ &= exact_range(p);
    }
  if (count == 0 || !exact_) return;
  y0_ = y0;
  height_ = y1 - y0;
  count_ = count;
}

// The bands, built at the first count (the tree query decides most pieces, often all). A count scans one band,
// so bands of a few segments each: about one row per two raw points, fewer where the long segments (chords
// across a large radius' arc) would fill more than 8 bands each on average (the entries grow with the rows as
// the segments' summed heights do). Stored as one array with row starts.
void WindingIndex::build() const {
  double climb = 0;
  for (const RawLoop& l : loops_)
    for (std::size_t k = 0; k < l.points.size(); ++k)
      climb += std::abs(l.points[k].y - l.points[(k + 1) % l.points.size()].y);
  const double n = static_cast<double>(count_);
  const double fit = climb > 0 ? 6 * n * height_ / climb : n;
  rows_ = static_cast<int>(std::clamp(std::min(n / 2, fit), 1.0, 65536.0));
  inverse_ = height_ > 0 ? rows_ / height_ : 0;
  band_start_.assign(static_cast<std::size_t>(rows_) + 2, 0);
  // With a margin, so that a query's rounded height finds every segment that reaches it exactly.
  auto each_row = [&](auto&& visit) {
    for (std::uint32_t l = 0; l < loops_.size(); ++l) {
      const auto& pts = loops_[l].points;
      const std::uint32_t m = static_cast<std::uint32_t>(pts.size());
      for (std::uint32_t k = 0; k < m; ++k) {
        const Point a = pts[k], b = pts[(k + 1) % m];
        const double margin = 1e-6 * (1 + std::abs(a.y) + std::abs(b.y));
        for (int r = row(std::min(a.y, b.y) - margin); r <= row(std::max(a.y, b.y) + margin); ++r) visit(r, l, k);
      }
    }
  };
  each_row([&](int r, std::uint32_t, std::uint32_t) { ++band_start_[r + 1]; });
  for (std::size_t r = 1; r < band_start_.size(); ++r) band_start_[r] += band_start_[r - 1];
  refs_.resize(band_start_.back());
  std::vector<std::uint32_t> fill(band_start_.begin(), band_start_.end() - 1);
  each_row([&](int r, std::uint32_t l, std::uint32_t k) { refs_[fill[r]++] = {l, k}; });
}

int WindingIndex::row(double y) const {
  return std::clamp(static_cast<int>((y - y0_) * inverse_), 0, rows_);
}

// The winding number just right of loop `loop`'s segment `seg` at t = j / 2^k (0 < t < 1), counted along a ray
// towards +x, exactly (stages.h): the point is read as shifted like the segment there (vertex_shift), then by δ
// along the segment's right normal, δ smaller than every shift, so segments through it (vertices on it,
// collinear overlaps, a horizontal ray along horizontal segments) are counted where the shifted copies lie, as
// the sweep crosses them. All coordinates are in grid units times 2^k.
int WindingIndex::right_of(std::uint32_t loop, std::uint32_t seg, std::int64_t j, int k) const {
  const auto& own = loops_[loop].points;
  const std::uint32_t n = static_cast<std::uint32_t>(own.size());
  const Fixed a = fixed(own[seg]), b = fixed(own[(seg + 1) % n]);
  const Wide whole = Wide{1} << k, sa = vertex_shift(loop, seg), sb = vertex_shift(loop, (seg + 1) % n);
  const Fixed p{(whole - j) * a.x + j * b.x, (whole - j) * a.y + j * b.y};
  const Wide sp = (whole - j) * sa + j * sb;
  const Wide nx = b.y - a.y, ny = a.x - b.x;  // the right normal
  int w = outside_;
  // The own segment, shifted: the point lies west of it when it runs downwards (-1, as any downward crossing);
  // a horizontal one runs downwards once shifted when its end's shift is the lower.
  if (a.y != b.y ? nx < 0 : sb < sa) w -= 1;
  // Is vertex q (shift sq) above the shifted point? Ties go by the shifts' ε1, then by δ, then count as below.
  auto above = [&](const Fixed& q, Wide sq) {
    if (q.y != p.y) return q.y > p.y;
    if (sq != sp) return sq > sp;
    return ny < 0;
  };
  const double f = static_cast<double>(j) / static_cast<double>(whole);
  const double x = own[seg].x + f * (own[(seg + 1) % n].x - own[seg].x);
  const double y = own[seg].y + f * (own[(seg + 1) % n].y - own[seg].y);
  if (band_start_.empty()) build();
  const int band = row(y);
  for (std::uint32_t i = band_start_[band]; i < band_start_[band + 1]; ++i) {
    const auto [m, e] = refs_[i];
    if (m == loop && e == seg) continue;
    const auto& pts = loops_[m].points;
    const std::uint32_t next = static_cast<std::uint32_t>((e + 1) % pts.size());
    // In doubles first, with a margin far above their rounding: wholly west of the point, above or below its
    // ray, or crossing the ray wholly east of it (the point then lies left of an upward segment).
    const Point u = pts[e], v = pts[next];
    if (std::max(u.x, v.x) < x - 1) continue;
    const double lo = std::min(u.y, v.y), hi = std::max(u.y, v.y), margin = 1e-6 * (1 + std::abs(y));
    if (lo > y + margin || hi < y - margin) continue;
    if (lo < y - margin && hi > y + margin && std::min(u.x, v.x) > x + margin) {
      w += v.y > u.y ? 1 : -1;
      continue;
    }
    const Fixed c = fixed(pts[e], k), d = fixed(pts[next], k);
    const Wide sc = vertex_shift(m, e) * whole, sd = vertex_shift(m, next) * whole;
    const bool up = above(d, sd);
    if (above(c, sc) == up) continue;
    bool left;
    const Wide bx = d.x - c.x, by = d.y - c.y, cx = p.x - c.x, cy = p.y - c.y;
    const Wide o = bx * cy - by * cx;
    if (o != 0) {
      left = o > 0;
    } else {
      const Wide beta = sd - sc, gamma = sp - sc;
      const Wide e1 = gamma * bx - beta * cx, e2 = beta * cy - gamma * by;
      left = e1 != 0 ? e1 > 0 : e2 != 0 ? e2 > 0 : bx * ny - by * nx > 0;  // then δ
    }
    if (up && left) ++w;
    if (!up && !left) --w;
  }
  return w;
}

}  // namespace vepro::amobs::detail
