// Profile jobs: a drawing's outlines cut out (or along) with the tool centre on the AMOBS offset, tabs and lead arcs.
#pragma once

#include "geometry.h"
#include "path_job.h"
#include "pocket_plan.h"

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace vepro::jobs {

// outside: the drawing's filled region is the part, the tool stays off it (outer contours cut outside, holes
// inside); inside: the filled region is waste (a window), the tool stays in it; on: the tool centre on the line.
enum class Side { kOutside, kInside, kOn };

// Everything in millimetres as a CAM user gives it; docs/reference/jobs.md, "vepro profile".
struct ProfileOptions {
  Side side = Side::kOutside;
  double tool_diameter = 0;  // required
  double depth = 0;          // required: below the stock top
  double step_down = 0;      // 0: the whole depth in one level
  double stock_top = 0;
  double clearance = 2;      // above the stock top: where rapids end
  double safe_z = 0;         // absolute; NaN: stock top + 5
  Direction direction = Direction::kClimb;
  double ramp_degrees = 3;   // slope of the descent along the lead-in and the outline, level to level
  int tabs = 0;              // per outline
  double tab_width = 0;      // mm, the bridge's width at its top along the slot's centre line; 0: the tool diameter
  double tab_height = 0;     // mm above the final depth; 0: a third of the depth, at most 1.5 mm
  double lead_radius = 0;    // mm; 0: the tool radius (the smallest the lead arcs take)
  double counts_per_mm = 1000;
};

// The tabs' sides are ramps of this slope (rise per run): the tool never descends straight into the material
// at a tab's end, and the tab's foot is wider than its top by twice its height.
inline constexpr double kTabSideSlope = 1.0;
// Where the path is sampled (counts): the Z of the ramps and tab sides is exact at these points.
inline constexpr double kProfileSample = 100;
// A stretch of path that turns by more than this (one vertex or an arc) is a corner: tabs avoid corners.
inline constexpr double kProfileCornerDegrees = 20;

// One loop the tool centre follows: the offset of one outline, oriented for the direction, starting at the lead point.
struct ProfileLoop {
  std::vector<CountPoint> path;  // closed, the first point not repeated; path[0] is where the lead arcs meet it
  bool kept_inside = false;      // the kept material lies inside the loop (an outside profile of an outer contour)
  double lead_radius = 0;        // counts; 0: no lead arcs fit (the tool ramps in along the loop)
  std::vector<double> tab_centres;  // counts along the loop from path[0]
  std::size_t outline = 0;          // its number among the offset loops (notes name it loop n + 1)
};

struct ProfilePlan {
  std::vector<ProfileLoop> loops;  // in cutting order: inner contours first, nearest next
  // The tool centre's whole path, one piece per loop (x, y, z counts): the lead-in, the ramp and every level, the
  // tabs on the levels below their top, the lead-out.
  std::vector<PathPiece> pieces;
  // The region the tool centre may cut in, for the check's walls (even-odd); empty for --side on.
  std::vector<BaseSet> walls;
  std::vector<std::int32_t> levels;  // counts, top down
  std::int32_t tab_z = 0;            // counts: the top of the tabs (no tabs: below the final depth)
  double tab_width = 0, tab_height = 0;  // mm, as used
  std::int32_t x0 = 0, y0 = 0, safe_z = 0, clearance_z = 0;
  std::vector<std::string> notes;  // what the planner dropped or moved, for stderr and summary.txt
};

// Plans the profile of every closed set of the drawing: the AMOBS offset (vm::offset_curves, GCO's engine) at
// the tool radius towards the waste (0 on the line), each loop oriented for the direction (climb: the kept
// material on the right of travel, spindle clockwise), started at the middle of its longest run between
// corners, entered and left by tangent quarter arcs on the waste side, descended at the ramp slope along the
// lead-in and the loop from level to level with one whole lap at each level, tabs evenly spaced and moved off
// corners. Throws std::invalid_argument for bad options or a drawing without closed sets.
ProfilePlan plan_profile(const std::vector<BaseSet>& sets, const ProfileOptions& options);

}  // namespace vepro::jobs
