// How much of what a pocket's smallest tool can reach at the final depth a stream swept: the measure of rest machining.
#pragma once

#include "check.h"
#include "pocket_plan.h"

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

namespace vepro::jobs {

struct Coverage {
  double reachable_mm2 = 0;  // within reach of the smallest tool's centres (the regions opened by its radius)
  double swept_mm2 = 0;      // of that, swept by the stream's cutting setpoints at or below the final depth
  double fraction() const { return reachable_mm2 > 0 ? swept_mm2 / reachable_mm2 : 1; }
};

// On a raster of `cell_counts`: the reachable area is every cell within the smallest tool's radius of the
// inside of the regions' offset at minus that radius (AMOBS), inside the regions; a setpoint sweeps the cells
// within the radius of the tool in the spindle (`tool_diameters`: tool number -> mm; the plan's first tool for
// any other number). The final depth is the plan's deepest level.
Coverage measure_coverage(const PocketPlan& plan, std::span<const Setpoint> stream,
                          const std::vector<std::pair<std::uint32_t, double>>& tool_diameters, double counts_per_mm,
                          double cell_counts = 50);
// The same at one level of the plan for a tool of `reach_diameter` (mm; the smallest tool of the sequence entries
// that cut at that level), with only the setpoints at that Z: the levels below, which also clear it, do not hide
// what the steps at the level left.
Coverage measure_level_coverage(const PocketPlan& plan, std::span<const Setpoint> stream,
                                const std::vector<std::pair<std::uint32_t, double>>& tool_diameters, double counts_per_mm,
                                std::int32_t level, double reach_diameter, double cell_counts = 50);

}  // namespace vepro::jobs
