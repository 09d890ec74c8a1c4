// Pocket planning: regions from the drawing, levels, offset passes per region, and the links the DCU may make at depth.
#include "pocket_plan.h"

#include "peripherals/dcu.h"
#include "vm/vector_unit.h"

#include <algorithm>
#include <cmath>
#include <limits>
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
  std::vector<CountPoint> uncut;  // the first point of every loop left uncut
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
      dcu.observe_skips([&](auto loop) { step.uncut.push_back({loop.front()[0], loop.front()[1]}); });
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

 private:
  periph::Motion motion_;
  std::array<std::int32_t, 3> position_{};
};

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
  positive(o.tool_diameter, "--tool-diameter");
  positive(o.depth, "--depth");
  positive(o.stepover, "--stepover");
  if (o.stepover > o.tool_diameter) bad("--stepover must not exceed the tool diameter (material would stay between passes)");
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
  const double step_down = o.step_down > 0 ? std::min(o.step_down, o.depth) : o.depth;
  const auto level_count = static_cast<std::size_t>(std::ceil(o.depth / step_down - 1e-9));
  for (std::size_t k = 1; k <= level_count; ++k)
    plan.levels.push_back(counts(o.stock_top - std::min(o.depth, static_cast<double>(k) * step_down), cpm));

  std::vector<BaseSet> closed;
  for (std::size_t i = 0; i < sets.size(); ++i) {
    if (!sets[i].closed || sets[i].points.size() < 3) {
      plan.notes.push_back("ignored base set " + std::to_string(i) + ": a pocket needs closed outlines, this one is open");
      continue;
    }
    closed.push_back(std::move(sets[i]));
  }
  if (closed.empty()) bad("the drawing has no closed outline to pocket");

  const double radius = o.tool_diameter / 2 * cpm, allowance = o.allowance * cpm, stepover = o.stepover * cpm;
  struct Planned {
    Region region;
    std::vector<periph::Curve> clearing;
    std::vector<std::int32_t> radii;
    std::optional<periph::Curve> finish;
  };
  std::vector<Planned> planned;
  for (std::vector<BaseSet>& sets_of_region : split_regions(closed)) {
    orient(sets_of_region, o.direction);
    Planned p;
    p.region.box = bounding_box(sets_of_region);
    p.region.sets = std::move(sets_of_region);
    const periph::Curve base = base_curve(p.region.sets);
    auto offset_at = [&](double r) { return plan.offsets->offset(base, static_cast<std::int32_t>(std::lround(r))); };
    for (std::size_t k = 0; k < kMaxPasses; ++k) {
      const double r = -(radius + allowance + static_cast<double>(k) * stepover);
      periph::Curve c = offset_at(r);
      if (c.length() == 0) break;
      p.radii.push_back(static_cast<std::int32_t>(std::lround(r)));
      p.clearing.push_back(std::move(c));
    }
    if (p.clearing.empty()) {
      std::ostringstream note;
      note << "region " << mm_box(p.region.box, cpm) << ": the " << o.tool_diameter
           << " mm tool fits nowhere in it (a smaller tool is needed); not cut";
      plan.notes.push_back(note.str());
      continue;
    }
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
    if (o.finish_pass) {
      periph::Curve c = offset_at(-radius);
      if (c.length()) p.finish = std::move(c);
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

  DryRun dry(plan);
  const auto cap = static_cast<std::int32_t>(std::lround(o.tool_diameter * cpm));
  const auto helix = static_cast<std::int32_t>(std::lround(kHelixRadius * radius));
  const auto min_helix = std::max<std::int32_t>(1, static_cast<std::int32_t>(std::lround(kMinHelixRadius * radius)));
  std::uint32_t element = 0;
  for (Planned& p : ordered) {
    Region& region = p.region;
    region.first_element = element;
    for (const BaseSet& s : region.sets) element += static_cast<std::uint32_t>(s.points.size() + 1);
    region.last_element = element - 1;
    region.first_step = static_cast<std::uint32_t>(plan.steps.size());
    const Walls walls(region.sets);
    // The level's passes as the program hands them to the DCU: one curve, outermost pass first.
    periph::Curve level = p.clearing.front();
    for (std::size_t k = 1; k < p.clearing.size(); ++k) level = level.concatenated(p.clearing[k]);
    // The material left where a step's entries go in: the stock top for the first level, the floor of the
    // level above for the others (the finish pass runs on the last level's floor).
    std::int32_t material_top = counts(o.stock_top, cpm);
    auto add_step = [&](std::int32_t z, bool finish) {
      Step step{z, static_cast<std::uint32_t>(plan.passes.size()), 0, finish};
      step.entry_z = std::min(plan.clearance_z, material_top + kEntryGap);
      const double keep = (finish ? radius : radius + allowance) - kWallTolerance;
      if (finish) plan.passes.push_back({static_cast<std::int32_t>(std::lround(-radius))});
      else
        for (std::int32_t r : p.radii) plan.passes.push_back({r});
      const StepMotion motion = dry.pass(finish ? *p.finish : level, z, step.entry_z, walls, keep, cap, helix, min_helix);
      step.link_limit = motion.link_limit;
      step.helix_radius = motion.helix_radius;
      if (!motion.uncut.empty()) {
        std::ostringstream note;
        note << "region " << mm_box(region.box, cpm) << ", level " << z / cpm << " mm: " << motion.uncut.size()
             << (motion.uncut.size() == 1 ? " loop" : " loops") << " (the first at (" << motion.uncut.front().x / cpm << ", "
             << motion.uncut.front().y / cpm << ") mm) fit neither a ramp nor a helix clear of the walls; not cut";
        plan.notes.push_back(note.str());
      }
      step.end_pass = static_cast<std::uint32_t>(plan.passes.size());
      plan.steps.push_back(step);
      material_top = z;
    };
    for (std::int32_t z : plan.levels) add_step(z, false);
    if (p.finish) add_step(plan.levels.back(), true);
    region.end_step = static_cast<std::uint32_t>(plan.steps.size());
    plan.regions.push_back(std::move(region));
  }
  return plan;
}

}  // namespace vepro::jobs
