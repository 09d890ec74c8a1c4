// Pocket planning: regions from the drawing, levels, offset passes per region, and the links the DCU may make at depth.
#include "pocket_plan.h"

#include "export/counted.h"
#include "peripherals/dcu.h"
#include "raster.h"
#include "vm/vector_unit.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace vepro::jobs {
namespace {

constexpr double kWallTolerance = 10;       // counts (µm): AMOBS' accuracy band, as `vepro check` allows
constexpr std::size_t kMaxPasses = 100000;  // per region: a stepover of one count on a 100 m part

std::string mm_box(const Box& b, double cpm) {
  std::ostringstream s;
  s.precision(6);
  s << "(" << b.min_x / cpm << ", " << b.min_y / cpm << ")..(" << b.max_x / cpm << ", " << b.max_y / cpm << ") mm";
  return s.str();
}

bool box_contains(const Box& b, double x, double y) { return x >= b.min_x && x <= b.max_x && y >= b.min_y && y <= b.max_y; }

// Connected regions: each contour at even nesting depth with the odd-depth contours directly inside it.
std::vector<std::vector<BaseSet>> split_regions(const std::vector<BaseSet>& sets) {
  const std::size_t n = sets.size();
  std::vector<Box> boxes;
  for (const BaseSet& s : sets) boxes.push_back(bounding_box(std::span(&s, 1)));
  std::vector<std::vector<std::size_t>> containers(n);
  for (std::size_t i = 0; i < n; ++i) {
    const CountPoint p = sets[i].points.front();
    for (std::size_t j = 0; j < n; ++j)
      if (j != i && box_contains(boxes[j], p.x, p.y) && inside(sets[j], p.x, p.y)) containers[i].push_back(j);
  }
  std::vector<std::vector<BaseSet>> regions;
  std::vector<std::size_t> region_of(n, SIZE_MAX);
  for (std::size_t i = 0; i < n; ++i)
    if (containers[i].size() % 2 == 0) region_of[i] = regions.size(), regions.push_back({sets[i]});
  for (std::size_t i = 0; i < n; ++i) {
    if (containers[i].size() % 2 == 0) continue;
    // The parent: the container one level up, the innermost (smallest) of them.
    std::size_t parent = SIZE_MAX;
    for (std::size_t j : containers[i])
      if (containers[j].size() + 1 == containers[i].size() &&
          (parent == SIZE_MAX || std::fabs(twice_signed_area(sets[j])) < std::fabs(twice_signed_area(sets[parent]))))
        parent = j;
    if (parent != SIZE_MAX) regions[region_of[parent]].push_back(sets[i]);
  }
  return regions;
}

void orient(std::vector<BaseSet>& region, Direction direction) {
  for (std::size_t i = 0; i < region.size(); ++i) {
    // Climb (M3): material on the right of travel, so the outer wall counter-clockwise, islands clockwise.
    const bool want_ccw = (i == 0) == (direction == Direction::kClimb);
    if ((twice_signed_area(region[i]) > 0) != want_ccw) std::reverse(region[i].points.begin(), region[i].points.end());
  }
}

// The region's sets as DDY leaves them in C(2): one piece per set, closing point repeated.
periph::Curve base_curve(const std::vector<BaseSet>& region) {
  std::vector<std::int32_t> xs, ys;
  std::vector<std::uint32_t> starts;
  for (const BaseSet& s : region) {
    starts.push_back(static_cast<std::uint32_t>(xs.size()));
    for (const CountPoint& p : s.points) xs.push_back(p.x), ys.push_back(p.y);
    xs.push_back(s.points.front().x), ys.push_back(s.points.front().y);
  }
  periph::Curve c;
  c.set_axis(1, std::move(xs), starts);
  c.set_axis(2, std::move(ys), starts);
  return c;
}

std::int32_t counts(double mm, double cpm) { return static_cast<std::int32_t>(std::lround(mm * cpm)); }

class NullSink : public periph::SetpointSink {
 public:
  void write(const periph::SetpointBlock&) override {}
};

// What a level's dry run settled: the link limit, the helix radius, and the loops no entry fits (left uncut).
struct StepMotion {
  std::int32_t link_limit = 0, helix_radius = 0;
  std::vector<std::vector<CountPoint>> uncut;  // every loop left uncut
};

// Replays the program's motion on a DCU that emits nothing, to learn where each pass leaves the tool and which
// links and helices it would make.
class DryRun {
 public:
  DryRun(const PocketPlan& plan) {
    motion_.interpolate = true;
    motion_.output = false;
    motion_.safe_z = plan.safe_z;
    motion_.clearance_z = plan.clearance_z;
    motion_.ramp_per_mille = plan.ramp_per_mille;
    position_ = {plan.x0, plan.y0, plan.safe_z};
  }
  // The largest link limit, at most `cap`, whose links all keep `clearance` from the walls, and the largest helix
  // radius from `helix` down to `min_helix` whose helices all keep it too (else -min_helix: those loops are not
  // cut); runs the curve with them.
  StepMotion pass(const periph::Curve& curves, std::int32_t z, std::int32_t entry_z, const Walls& walls, double clearance,
                  std::int32_t cap, std::int32_t helix, std::int32_t min_helix) {
    StepMotion step{cap, helix, {}};
    for (;;) {
      NullSink sink;
      periph::Dcu dcu({3, 50}, sink);
      std::vector<double> bad;
      bool bad_helix = false;
      step.uncut.clear();
      dcu.observe_links([&](std::span<const std::int32_t> a, std::span<const std::int32_t> b) {
        if (walls.segment_clearance(a[0], a[1], b[0], b[1], clearance) < clearance)
          bad.push_back(std::hypot(double(b[0]) - a[0], double(b[1]) - a[1]));
      });
      dcu.observe_helices([&](const periph::HelixCircle& h) {
        if (!walls.inside(h.cx, h.cy) || walls.any_closer(h.cx, h.cy, clearance + h.radius)) bad_helix = true;
      });
      dcu.observe_skips([&](auto loop) {
        auto& outline = step.uncut.emplace_back();
        for (const auto& p : loop) outline.push_back({p[0], p[1]});
      });
      std::array<std::int32_t, 3> start = position_, p = position_;
      p[2] = z;
      periph::Motion m = motion_;
      m.link_limit = step.link_limit;
      m.material_z = entry_z;
      m.helix_radius = step.helix_radius;
      dcu.move_to(start, m);
      dcu.out(curves, p, m);
      if (!bad.empty()) {
        step.link_limit =
            std::max(0, static_cast<std::int32_t>(std::floor(*std::min_element(bad.begin(), bad.end()))) - 1);
      } else if (bad_helix) {
        // Smaller circles, each three quarters of the last, down to the smallest; then none.
        const std::int32_t smaller = step.helix_radius * 3 / 4;
        step.helix_radius = step.helix_radius > min_helix ? std::max(smaller, min_helix) : -min_helix;
      } else {
        position_ = p;
        return step;
      }
    }
  }
  // The program changes tools at the safe height above where the last cut ended.
  void tool_change() { position_[2] = motion_.safe_z.value_or(position_[2]); }

 private:
  periph::Motion motion_;
  std::array<std::int32_t, 3> position_{};
};


constexpr double kRestCell = 100;        // counts: the raster of what the steps swept (rest machining)
constexpr double kSweptTolerance = 75;   // counts: material thinner than this beside a swept area counts as cut
constexpr double kBridge = 5000;         // counts: gaps of travel shorter than this between two rest runs are cut through

// One region's passes for one tool, as the program's GCO computes them.
struct RegionPasses {
  std::vector<periph::Curve> clearing;
  std::vector<std::int32_t> radii;
  std::optional<periph::Curve> finish;
};

RegionPasses plan_passes(const periph::Curve& base, vm::OffsetMemo& memo, double radius, double allowance, double stepover,
                         bool finish_pass) {
  RegionPasses p;
  auto offset_at = [&](double r) { return memo.offset(base, static_cast<std::int32_t>(std::lround(r))); };
  for (std::size_t k = 0; k < kMaxPasses; ++k) {
    const double r = -(radius + allowance + static_cast<double>(k) * stepover);
    periph::Curve c = offset_at(r);
    if (c.length() == 0) break;
    p.radii.push_back(static_cast<std::int32_t>(std::lround(r)));
    p.clearing.push_back(std::move(c));
  }
  if (p.clearing.empty()) return p;
  if (stepover > radius) {
    // Passes farther apart than the tool radius can leave a rib at the centre: one more pass just short of
    // where the region vanishes.
    double lo = p.radii.back() - stepover, hi = p.radii.back();  // offset(lo) empty, offset(hi) not
    for (int i = 0; i < 6; ++i) {
      const double mid = (lo + hi) / 2;
      (offset_at(mid).length() ? hi : lo) = mid;
    }
    if (p.radii.back() - hi > radius / 4) {
      p.radii.push_back(static_cast<std::int32_t>(std::lround(hi)));
      p.clearing.push_back(offset_at(hi));
    }
  }
  if (finish_pass) {
    periph::Curve c = offset_at(-radius);
    if (c.length()) p.finish = std::move(c);
  }
  return p;
}

// The ranges of a pass' curves where the tool reaches material still to cut (`need`: the cells within the tool
// radius of it), each run grown by `overlap` of travel at both ends, so it starts and ends in cleared area, and
// runs less than kBridge apart along a loop joined (cutting through the gap costs less than a retract).
std::vector<Range> needed_ranges(const periph::Curve& c, const Raster& need, double overlap) {
  std::vector<Range> out;
  for (std::size_t piece = 0; piece < c.piece_count(); ++piece) {
    const auto [b, e] = c.piece(piece);
    if (e - b < 2) continue;
    const bool closed = c.at(1, b) == c.at(1, e - 1) && c.at(2, b) == c.at(2, e - 1);
    const std::size_t m = closed ? e - b - 1 : e - b;  // distinct points, cyclic when closed
    auto x = [&](std::size_t i) { return double(c.at(1, b + i)); };
    auto y = [&](std::size_t i) { return double(c.at(2, b + i)); };
    auto next = [&](std::size_t i) { return closed ? (i + 1) % m : i + 1; };
    auto prev = [&](std::size_t i) { return closed ? (i + m - 1) % m : i - 1; };
    auto gap = [&](std::size_t i, std::size_t j) { return std::hypot(x(j) - x(i), y(j) - y(i)); };
    auto has_prev = [&](std::size_t i) { return closed || i > 0; };
    auto has_next = [&](std::size_t i) { return closed || i + 1 < m; };
    std::vector<char> flag(m);
    std::size_t count = 0;
    for (std::size_t i = 0; i < m; ++i) count += static_cast<std::size_t>(flag[i] = need.at(x(i), y(i)));
    if (count == 0) continue;
    if (count < m) {
      std::vector<char> grown = flag;
      auto grow = [&](std::size_t from, bool forward) {
        double travelled = 0;
        for (std::size_t k = from, steps = 0; travelled < overlap && steps < m && (forward ? has_next(k) : has_prev(k)); ++steps) {
          const std::size_t q = forward ? next(k) : prev(k);
          travelled += gap(k, q);
          grown[q] = 1, k = q;
        }
      };
      for (std::size_t i = 0; i < m; ++i) {
        if (!flag[i]) continue;
        if (!has_prev(i) || !flag[prev(i)]) grow(i, false);
        if (!has_next(i) || !flag[next(i)]) grow(i, true);
      }
      // Short gaps between runs are cut through: a gap starts after a set point and ends before the next one.
      for (std::size_t i = 0; i < m; ++i) {
        if (grown[i] || !has_prev(i) || !grown[prev(i)]) continue;
        double length = gap(prev(i), i);
        std::size_t k = i, steps = 0;
        while (!grown[k] && has_next(k) && steps < m) length += gap(k, next(k)), k = next(k), ++steps;
        if (grown[k] && length < kBridge)
          for (std::size_t j = i; j != k; j = next(j)) grown[j] = 1;
      }
      flag = std::move(grown);
      count = static_cast<std::size_t>(std::count(flag.begin(), flag.end(), 1));
    }
    auto add = [&](std::size_t first, std::size_t last) {
      if (first == last) (last + 1 < e ? ++last : --first);
      out.push_back({static_cast<std::uint32_t>(first), static_cast<std::uint32_t>(last)});
    };
    // A run across a loop's start would be two ranges, the second beginning at the seam inside material, where the
    // DCU (taking pieces nearest first) may enter it straight down: such a loop is cut whole, one closed piece
    // entered by a ramp or a helix like any loop.
    if (count == m || (closed && flag[0] && flag[m - 1])) {
      add(b, e - 1);
      continue;
    }
    // Runs in travel order; on a loop from just after a point not cut.
    std::size_t origin = 0;
    if (closed)
      while (flag[origin]) ++origin;
    for (std::size_t step = 0; step < m; ++step) {
      const std::size_t i = closed ? (origin + 1 + step) % m : step;
      if (!flag[i] || (has_prev(i) && flag[prev(i)])) continue;  // not the first point of a run
      std::size_t last = i, steps = 0;
      while (has_next(last) && flag[next(last)] && steps < m) last = next(last), ++steps;
      add(b + i, b + last);  // never across the loop's start (above)
    }
  }
  return out;
}

// What rest machining knows of one region: its material, and at each level what the steps so far swept there.
struct RestState {
  Box box;
  Raster inside;
  std::map<std::int32_t, Raster> cleared;  // by level Z: swept by a step at that level or a deeper one
};

// The highest material a rest step at level `z` meets: the earlier steps cleared each level down from the top
// (a step clears its level and those above it), so under the step's footprint (its tool discs, two cells wider
// for the raster's borders) the material still left at `z` (`left`) stands as high as the lowest level above `z`
// not clearing all of it, or `stock_top`.
std::int32_t rest_material_top(const RestState& state, const Raster& left, const periph::Curve& level, double radius,
                               std::int32_t z, const std::vector<std::int32_t>& levels, std::int32_t stock_top) {
  Raster touched(state.box, kRestCell);
  const std::span<const std::int32_t> xs = level.axis(1), ys = level.axis(2);
  for (std::size_t i = 0; i < xs.size(); ++i) touched.stamp_disc(xs[i], ys[i], radius + 2 * kRestCell);
  touched.intersect(left);
  if (!touched.any()) return z;  // all of it cleared at this level already
  std::int32_t top = stock_top;
  for (std::int32_t above : levels) {  // top down
    if (above <= z) break;
    const auto cleared = state.cleared.find(above);
    if (cleared == state.cleared.end()) break;
    Raster uncleared = touched;
    uncleared.subtract(cleared->second);
    if (uncleared.any()) break;
    top = above;
  }
  return top;
}

std::vector<std::vector<CountPoint>> polygons(const std::vector<BaseSet>& sets) {
  std::vector<std::vector<CountPoint>> p;
  for (const BaseSet& s : sets) p.push_back(s.points);
  return p;
}

}  // namespace

bool can_enter(std::span<const std::array<std::int32_t, periph::kMaxAxis>> loop, std::int32_t top, std::int32_t ramp_per_mille,
               std::int32_t helix_radius, const Walls& walls, double clearance) {
  switch (periph::entry_kind(loop, top, ramp_per_mille, helix_radius)) {
    case periph::EntryKind::kRamp: return true;
    case periph::EntryKind::kHelix: {
      const periph::HelixCircle h = periph::helix_circle(loop, helix_radius);
      return walls.inside(h.cx, h.cy) && !walls.any_closer(h.cx, h.cy, clearance + h.radius);
    }
    case periph::EntryKind::kNone: break;
  }
  return false;
}

PocketPlan plan_pocket(std::vector<BaseSet> sets, const PocketOptions& o) {
  auto bad = [](const std::string& what) { throw std::invalid_argument(what); };
  auto positive = [&](double v, const char* name) {
    if (!(v > 0 && std::isfinite(v))) bad(std::string(name) + " must be a positive number of mm");
  };
  const std::vector<SequenceEntry> entries = o.sequence.empty() ? std::vector<SequenceEntry>{{o.tool_diameter, o.depth}} : o.sequence;
  auto stepover_of = [&](double diameter) { return o.stepover_fraction > 0 ? o.stepover_fraction * diameter : o.stepover; };
  for (const SequenceEntry& e : entries) {
    positive(e.diameter, "--tool-diameter");
    positive(e.depth, "--depth");
    positive(stepover_of(e.diameter), "--stepover");
    if (stepover_of(e.diameter) > e.diameter)
      bad("--stepover must not exceed the tool diameter (material would stay between passes)");
  }
  if (!(o.step_down >= 0 && std::isfinite(o.step_down))) bad("--step-down must be a positive number of mm");
  if (!(o.allowance >= 0 && std::isfinite(o.allowance))) bad("--allowance must be zero or a positive number of mm");
  if (!(o.clearance > 0 && std::isfinite(o.clearance))) bad("--clearance must be a positive number of mm");
  if (!std::isfinite(o.stock_top)) bad("--stock-top must be a number");
  const double safe_mm = std::isnan(o.safe_z) ? o.stock_top + 5 : o.safe_z;
  if (!std::isfinite(safe_mm) || safe_mm < o.stock_top + o.clearance)
    bad("--safe-z must lie at or above the clearance plane (stock top + clearance)");
  if (o.entry == Entry::kRamp && !(o.ramp_degrees > 0 && o.ramp_degrees <= 45)) bad("--ramp-angle must be in (0, 45] degrees");
  const double cpm = o.counts_per_mm;

  PocketPlan plan;
  plan.offsets = std::make_shared<vm::OffsetMemo>();
  plan.safe_z = counts(safe_mm, cpm);
  plan.clearance_z = counts(o.stock_top + o.clearance, cpm);
  plan.ramp_per_mille =
      o.entry == Entry::kRamp ? std::max<std::int32_t>(1, counts(std::tan(o.ramp_degrees * std::numbers::pi / 180), 1000)) : 0;
  // Levels of one entry: stock top − k·step-down down to its depth.
  auto levels_of = [&](double depth) {
    const double step_down = o.step_down > 0 ? std::min(o.step_down, depth) : depth;
    const auto level_count = static_cast<std::size_t>(std::ceil(depth / step_down - 1e-9));
    std::vector<std::int32_t> levels;
    for (std::size_t k = 1; k <= level_count; ++k)
      levels.push_back(counts(o.stock_top - std::min(depth, static_cast<double>(k) * step_down), cpm));
    return levels;
  };
  std::vector<std::uint32_t> entry_tool;
  for (const SequenceEntry& e : entries) {
    auto same = std::find_if(plan.tools.begin(), plan.tools.end(), [&](const Tool& t) { return t.diameter == e.diameter; });
    if (same == plan.tools.end())
      same = plan.tools.insert(plan.tools.end(), {e.diameter, static_cast<std::int32_t>(std::lround(e.diameter / 2 * cpm))});
    entry_tool.push_back(static_cast<std::uint32_t>(same - plan.tools.begin()));
    for (std::int32_t z : levels_of(e.depth)) plan.levels.push_back(z);
  }
  std::sort(plan.levels.begin(), plan.levels.end(), std::greater<>());
  plan.levels.erase(std::unique(plan.levels.begin(), plan.levels.end()), plan.levels.end());

  std::vector<BaseSet> closed;
  for (std::size_t i = 0; i < sets.size(); ++i) {
    if (!sets[i].closed || sets[i].points.size() < 3) {
      plan.notes.push_back("ignored base set " + std::to_string(i) + ": a pocket needs closed outlines, this one is open");
      continue;
    }
    closed.push_back(std::move(sets[i]));
  }
  if (closed.empty()) bad("the drawing has no closed outline to pocket");

  const double allowance = o.allowance * cpm;
  struct Planned {
    Region region;
    std::vector<RegionPasses> passes;  // per tool
  };
  std::vector<Planned> planned;
  for (std::vector<BaseSet>& sets_of_region : split_regions(closed)) {
    orient(sets_of_region, o.direction);
    Planned p;
    p.region.box = bounding_box(sets_of_region);
    p.region.sets = std::move(sets_of_region);
    const periph::Curve base = base_curve(p.region.sets);
    bool fits = false;
    for (const Tool& t : plan.tools) {
      p.passes.push_back(plan_passes(base, *plan.offsets, t.diameter / 2 * cpm, allowance, stepover_of(t.diameter) * cpm, o.finish_pass));
      fits = fits || !p.passes.back().clearing.empty();
    }
    if (!fits) {
      double smallest = plan.tools.front().diameter;
      for (const Tool& t : plan.tools) smallest = std::min(smallest, t.diameter);
      std::ostringstream note;
      note << "region " << mm_box(p.region.box, cpm) << ": the " << smallest
           << " mm tool fits nowhere in it (a smaller tool is needed); not cut";
      plan.notes.push_back(note.str());
      for (const BaseSet& set : p.region.sets) plan.not_cut.push_back({set.points, plan.levels.back()});
      continue;
    }
    planned.push_back(std::move(p));
  }
  if (planned.empty()) bad("nothing to cut: the tool fits in no region of the drawing");

  // Nearest region next, from the start position.
  std::vector<Planned> ordered;
  double cx = plan.x0, cy = plan.y0;
  while (!planned.empty()) {
    auto next = std::min_element(planned.begin(), planned.end(), [&](const Planned& a, const Planned& b) {
      auto d = [&](const Box& x) { return std::hypot((x.min_x + x.max_x) / 2 - cx, (x.min_y + x.max_y) / 2 - cy); };
      return d(a.region.box) < d(b.region.box);
    });
    cx = (next->region.box.min_x + next->region.box.max_x) / 2, cy = (next->region.box.min_y + next->region.box.max_y) / 2;
    ordered.push_back(std::move(*next));
    planned.erase(next);
  }
  std::uint32_t element = 0;
  for (Planned& p : ordered) {
    p.region.first_element = element;
    for (const BaseSet& s : p.region.sets) element += static_cast<std::uint32_t>(s.points.size() + 1);
    p.region.last_element = element - 1;
  }

  // Rest machining: every region's material in a raster, and per level what the steps so far swept.
  const bool rest = entries.size() > 1;
  std::vector<RestState> rest_state(rest ? ordered.size() : 0);
  for (std::size_t g = 0; g < rest_state.size(); ++g) {
    // Every pass lies inside its region; a swept disc reaching beyond the grid is clipped to it.
    RestState& state = rest_state[g];
    const double margin = 4 * kRestCell;
    const Box& b = ordered[g].region.box;
    state.box = {b.min_x - margin, b.min_y - margin, b.max_x + margin, b.max_y + margin};
    state.inside = Raster(state.box, kRestCell);
    state.inside.fill_inside(polygons(ordered[g].region.sets));
  }

  DryRun dry(plan);
  std::optional<std::uint32_t> tool_in_spindle;
  struct Skipped {
    NotCut loop;
    std::uint32_t region;
    std::size_t later_visits;  // visits from this index on come after the one that skipped the loop
  };
  std::vector<Skipped> skipped;
  for (std::size_t e = 0; e < entries.size(); ++e) {
    const std::uint32_t t = entry_tool[e];
    const double radius = plan.tools[t].diameter / 2 * cpm;
    const auto cap = static_cast<std::int32_t>(std::lround(plan.tools[t].diameter * cpm));
    const auto helix = static_cast<std::int32_t>(std::lround(kHelixRadius * radius));
    const auto min_helix = std::max<std::int32_t>(1, static_cast<std::int32_t>(std::lround(kMinHelixRadius * radius)));
    const std::vector<std::int32_t> levels = levels_of(entries[e].depth);
    for (std::size_t g = 0; g < ordered.size(); ++g) {
      const RegionPasses& rp = ordered[g].passes[t];
      if (rp.clearing.empty()) continue;
      const Walls walls(ordered[g].region.sets);
      Visit visit{static_cast<std::uint32_t>(g), t, static_cast<std::uint32_t>(plan.steps.size()), 0};
      // The material left where a step's entries go in: the stock top for the visit's first level, the level
      // above for the others, whether or not a step was made there (a level with nothing left was cleared by the
      // earlier entries; where this tool cut the level above, it cut wherever its footprint met material).
      std::int32_t material_top = counts(o.stock_top, cpm);
      auto add_step = [&](std::int32_t z, bool finish) {
        const std::int32_t step_top = material_top;
        material_top = z;
        std::vector<const periph::Curve*> curves;
        std::vector<std::int32_t> radii;
        if (finish) {
          curves.push_back(&*rp.finish), radii.push_back(static_cast<std::int32_t>(std::lround(-radius)));
        } else {
          for (std::size_t k = 0; k < rp.clearing.size(); ++k) curves.push_back(&rp.clearing[k]), radii.push_back(rp.radii[k]);
        }
        // The ranges each pass cuts: everything, or where the tool reaches what the earlier steps left here.
        std::vector<std::vector<Range>> ranges(curves.size());
        std::optional<Raster> need, left;
        if (rest) {
          auto swept = rest_state[g].cleared.find(z);
          if (swept != rest_state[g].cleared.end() && swept->second.any()) {
            left = rest_state[g].inside;
            left->subtract(swept->second);
            need = left->dilated(radius);
          }
        }
        for (std::size_t k = 0; k < curves.size(); ++k) {
          if (need) ranges[k] = needed_ranges(*curves[k], *need, radius);
          else ranges[k] = {{0, static_cast<std::uint32_t>(curves[k]->length() - 1)}};
        }
        // The level as the program hands it to the DCU: the ranges of every pass, outermost pass first.
        std::optional<periph::Curve> level;
        Step step{z, static_cast<std::uint32_t>(plan.passes.size()), 0, finish};

        for (std::size_t k = 0; k < curves.size(); ++k) {
          if (ranges[k].empty()) continue;
          Pass pass{radii[k], static_cast<std::uint32_t>(plan.ranges.size()), 0};
          for (const Range& r : ranges[k]) {
            plan.ranges.push_back(r);
            const periph::Curve piece = curves[k]->slice(r.first, r.last);
            level = level ? level->concatenated(piece) : piece;
          }
          pass.end_range = static_cast<std::uint32_t>(plan.ranges.size());
          plan.passes.push_back(pass);
        }
        if (!level) return;  // nothing left at this level for this tool
        const std::int32_t top = left ? std::min(step_top, rest_material_top(rest_state[g], *left, *level, radius, z, plan.levels, step_top))
                                      : step_top;
        step.entry_z = std::min(plan.clearance_z, top + kEntryGap);
        if (tool_in_spindle && *tool_in_spindle != t) dry.tool_change();
        tool_in_spindle = t;
        const double keep = (finish ? radius : radius + allowance) - kWallTolerance;
        const StepMotion motion = dry.pass(*level, z, step.entry_z, walls, keep, cap, helix, min_helix);
        step.link_limit = motion.link_limit;
        step.helix_radius = motion.helix_radius;
        if (!motion.uncut.empty()) {
          std::ostringstream note;
          note << "region " << mm_box(ordered[g].region.box, cpm) << ", level " << z / cpm << " mm, " << plan.tools[t].diameter
               << " mm tool: " << output::counted(motion.uncut.size(), "loop", "loops") << " (the first at ("
               << motion.uncut.front().front().x / cpm << ", " << motion.uncut.front().front().y / cpm
               << ") mm) fit neither a ramp nor a helix clear of the walls; not cut";
          plan.notes.push_back(note.str());
          for (const std::vector<CountPoint>& loop : motion.uncut)
            skipped.push_back({{loop, z}, static_cast<std::uint32_t>(g), plan.visits.size() + 1});
        }
        step.end_pass = static_cast<std::uint32_t>(plan.passes.size());
        plan.steps.push_back(step);
        if (rest && e + 1 < entries.size()) {
          // What this step swept clears its level and every level above it (for the entries after it).
          RestState& state = rest_state[g];
          Raster swept(state.box, kRestCell);
          const std::span<const std::int32_t> xs = level->axis(1), ys = level->axis(2);
          for (std::size_t i = 0; i < xs.size(); ++i) swept.stamp_disc(xs[i], ys[i], radius + kSweptTolerance);
          for (std::int32_t above : plan.levels) {
            if (above < z) continue;
            auto [at, added] = state.cleared.try_emplace(above, swept);
            if (!added) at->second.unite(swept);
          }
        }
      };
      for (std::int32_t z : levels) add_step(z, false);
      if (rp.finish) add_step(levels.back(), true);
      visit.end_step = static_cast<std::uint32_t>(plan.steps.size());
      if (visit.end_step > visit.first_step) plan.visits.push_back(visit);
    }
  }
  for (std::size_t t = 0; t < plan.tools.size(); ++t)
    if (std::none_of(plan.visits.begin(), plan.visits.end(), [&](const Visit& v) { return v.tool == t; })) {
      std::ostringstream note;
      note << "the " << plan.tools[t].diameter << " mm tool has nothing to cut (it fits nowhere, or the tools before it left nothing it reaches); no tool change for it";
      plan.notes.push_back(note.str());
    }
  // A loop one tool skipped is not cut when no later visit cuts its region at its level (a smaller tool there
  // takes what the larger one left).
  for (Skipped& s : skipped) {
    const bool taken = std::any_of(plan.visits.begin() + static_cast<std::ptrdiff_t>(std::min(s.later_visits, plan.visits.size())),
                                   plan.visits.end(), [&](const Visit& v) {
                                     if (v.region != s.region) return false;
                                     for (std::uint32_t k = v.first_step; k < v.end_step; ++k)
                                       if (plan.steps[k].z == s.loop.z && !plan.steps[k].finish) return true;
                                     return false;
                                   });
    if (!taken) plan.not_cut.push_back(std::move(s.loop));
  }
  for (Planned& p : ordered) plan.regions.push_back(std::move(p.region));
  return plan;
}

}  // namespace vepro::jobs
