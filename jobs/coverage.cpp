// The coverage measure of a pocketing stream: reachable area of the smallest tool vs the area the stream swept.
#include "coverage.h"

#include "amobs/amobs.h"
#include "raster.h"

#include <algorithm>
#include <cmath>

namespace vepro::jobs {

namespace {

// Reach of a tool of radius r_min against the cells swept by the setpoints that `counts` accepts.
template <class Counts>
Coverage measure(const PocketPlan& plan, std::span<const Setpoint> stream,
                 const std::vector<std::pair<std::uint32_t, double>>& tool_diameters, double cpm, double cell, double r_min,
                 Counts counts) {
  Coverage c;
  auto radius_of = [&](std::uint32_t tool) {
    for (const auto& [number, diameter] : tool_diameters)
      if (number == tool) return diameter / 2 * cpm;
    return plan.tools.front().diameter / 2 * cpm;
  };
  for (const Region& region : plan.regions) {
    const double margin = 2 * r_min + 4 * cell;
    const Box box{region.box.min_x - margin, region.box.min_y - margin, region.box.max_x + margin, region.box.max_y + margin};
    std::vector<amobs::Polyline> base;
    std::vector<std::vector<CountPoint>> outline;
    for (const BaseSet& s : region.sets) {
      amobs::Polyline p;
      for (const CountPoint& q : s.points) p.points.push_back({double(q.x), double(q.y)});
      base.push_back(std::move(p));
      outline.push_back(s.points);
    }
    std::vector<std::vector<CountPoint>> centres;
    for (const amobs::Polyline& p : amobs::offset(base, -r_min)) {
      if (!p.closed) continue;
      auto& poly = centres.emplace_back();
      for (const amobs::Point& q : p.points) poly.push_back({static_cast<std::int32_t>(std::lround(q.x)), static_cast<std::int32_t>(std::lround(q.y))});
    }
    Raster inside(box, cell), reach(box, cell), swept(box, cell);
    inside.fill_inside(outline);
    reach.fill_inside(centres);
    reach = reach.dilated(r_min);
    reach.intersect(inside);
    for (const Setpoint& s : stream)
      if (!s.rapid && counts(s) && s.x >= box.min_x && s.x <= box.max_x && s.y >= box.min_y && s.y <= box.max_y)
        swept.stamp_disc(s.x, s.y, radius_of(s.tool));
    swept.intersect(reach);
    c.reachable_mm2 += static_cast<double>(reach.count()) * reach.cell_area_mm2(cpm);
    c.swept_mm2 += static_cast<double>(swept.count()) * swept.cell_area_mm2(cpm);
  }
  return c;
}

}  // namespace

Coverage measure_coverage(const PocketPlan& plan, std::span<const Setpoint> stream,
                          const std::vector<std::pair<std::uint32_t, double>>& tool_diameters, double cpm, double cell) {
  if (plan.tools.empty() || plan.levels.empty()) return {};
  double smallest = plan.tools.front().diameter;
  for (const Tool& t : plan.tools) smallest = std::min(smallest, t.diameter);
  const double floor_z = plan.levels.back();
  return measure(plan, stream, tool_diameters, cpm, cell, smallest / 2 * cpm, [&](const Setpoint& s) { return s.z <= floor_z; });
}

Coverage measure_level_coverage(const PocketPlan& plan, std::span<const Setpoint> stream,
                                const std::vector<std::pair<std::uint32_t, double>>& tool_diameters, double cpm,
                                std::int32_t level, double reach_diameter, double cell) {
  return measure(plan, stream, tool_diameters, cpm, cell, reach_diameter / 2 * cpm, [&](const Setpoint& s) { return s.z == level; });
}

}  // namespace vepro::jobs
