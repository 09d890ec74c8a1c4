// AMOBS offsets (thesis ch. 3): the pipeline of the stages in amobs/offset/, in the order of docs/design/amobs.md's
// Method: clean and simplify, raw offset loops, their crossings, the CCO linking the valid pieces, the last check.
#include "amobs.h"
#include "offset/stages.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vepro::amobs {
namespace {

using namespace detail;

void check_options(double radius, const Options& options) {
  if (!std::isfinite(radius)) throw std::invalid_argument("offset radius is not finite");
  if (!(options.tolerance > 0) || !std::isfinite(options.tolerance))
    throw std::invalid_argument("tolerance must be a positive number of counts");
  if (options.grid < 1 || options.grid > 65536) throw std::invalid_argument("grid must be 1..65536 cells per side");
}

// The grid answers only even-odd ray casts (a few per closed set and per curve), and a ray visits one cell per
// column: about √n cells per side keep both the cells and the segments a ray meets near √n, where the full
// 256 × 256 was most of an offset of a few hundred points (0.23 of 0.55 ms for a 202-point traced bitmap).
int ray_cast_cells(std::size_t segments, int at_most) {
  const double side = std::ceil(std::sqrt(static_cast<double>(segments)));
  return static_cast<int>(std::clamp(side, 1.0, static_cast<double>(at_most)));
}

bool same_points(const std::vector<BaseSet>& a, const std::vector<BaseSet>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const BaseSet& s, const BaseSet& t) {
    return std::equal(s.points.begin(), s.points.end(), t.points.begin(), t.points.end(),
                      [](Point p, Point q) { return p.x == q.x && p.y == q.y; });
  });
}

}  // namespace

namespace detail {
// The region's boundary as the offsets see it: pieces inside the region (edges two sets share) do not count.
SegmentGrid base_grid(std::span<const Polyline> base_sets, const Options& options) {
  std::vector<BaseSet> sets = clean(base_sets);
  regularize(sets);
  return SegmentGrid(segments_of(sets), options.grid);
}
}  // namespace detail

std::vector<Polyline> offset(std::span<const Polyline> base_sets, double radius, const Options& options) {
  check_options(radius, options);
  std::vector<BaseSet> sets = clean(base_sets);
  if (radius == 0) {
    std::vector<Polyline> same;
    for (BaseSet& s : sets) {
      if (s.reversed) std::reverse(s.points.begin(), s.points.end());  // back to the caller's direction
      same.push_back({std::move(s.points), s.closed});
    }
    return same;
  }
  // The cleaned samples stay the reference of the last check where sets touch; the chords are new points.
  auto chords_of = [&](const std::vector<BaseSet>& from) {
    std::vector<BaseSet> chords;
    chords.reserve(from.size());
    for (const BaseSet& s : from) {
      BaseSet c{s.index, denoised(s.points, s.closed, options.tolerance), s.closed, s.reversed, s.touches};
      if (c.closed && c.points.size() > 2 && collinear(c.points)) c.points = slot_of(c.points);
      chords.push_back(std::move(c));
    }
    // Copies that differ only in points the chords drop (a contour given twice, once with a collinear extra
    // point) are the same boundary now, and count once as exact copies do.
    drop_duplicates(chords);
    return chords;
  };
  std::vector<BaseSet> samples = std::move(sets);
  sets = chords_of(samples);
  // Chords that keep every sample (staircases: every point a corner) are the samples: their contacts are found
  // once, by the rebuilding itself, and the rebuilt rings need no second pass.
  const bool kept_all = same_points(sets, samples);
  const bool touching = kept_all ? regularize(samples) : in_contact(sets);
  if (touching) {
    // Touching sets are rebuilt from their samples, before the chords: the chords of a stretch given twice need
    // not coincide (the greedy pass starts where each copy starts), so their region can differ from the
    // samples' (a fuzz input kept points 325 counts beyond r). The chords may touch anew: once more. (The chords
    // are only asked whether they touch, first: rebuilding them was a third of a traced bitmap's offset.)
    if (!kept_all) regularize(samples);
    sets = chords_of(samples);
    if (!same_points(sets, samples)) regularize(sets);
  } else {
    samples = {};  // not needed any more: the memory of a large input is its samples
  }
  const double r = std::abs(radius);
  std::vector<Segment> segments = segments_of(sets);
  const SegmentGrid grid(segments, ray_cast_cells(segments.size(), options.grid));  // even-odd ray casts
  const SegmentTree tree(std::move(segments));     // distances
  // Interference margin: ε, but never more than half the radius, so that tiny radii still trim.
  const double reach = r - std::min(options.tolerance, r / 2);
  // Where every set is closed and none crosses another, one raw loop per set and the winding numbers decide the
  // pieces exactly (Method 4); elsewhere both sides where needed and the distance probes.
  const std::optional<std::vector<Sides>> exact = winding_sides(sets, grid, radius, touching);
  std::vector<RawLoop> loops =
      raw_loops(sets, exact ? *exact : sides_needed(sets, grid, radius), r, options.tolerance / 4, tree, reach);
  mark_dead(loops, tree, reach);
  const std::vector<Event> events = intersections(loops);
  std::optional<WindingIndex> winding;
  if (exact) winding.emplace(loops, radius < 0);
  if (winding && !winding->exact()) winding.reset();  // beyond 2^31 counts: the probes decide
  std::vector<Polyline> curves = linked_curves(sets, loops, events, grid, tree, radius, options.tolerance, reach,
                                               winding ? &*winding : nullptr);
  if (!touching) return without_interference(std::move(curves), tree, reach);
  // e(j) (accuracy) measures from the samples' region, so the last check does too (a fuzz input kept a point
  // 1640 counts from a retraced stretch of the samples at r = 2035).
  const SegmentTree reference(segments_of(samples));
  return without_strays(without_interference(std::move(curves), reference, reach), reference, r + options.tolerance);
}

}  // namespace vepro::amobs
