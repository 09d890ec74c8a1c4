// Pocketing jobs: a drawing's filled regions to regions, levels and offset passes, with safe links planned.
#pragma once

#include "geometry.h"
#include "peripherals/curve.h"
#include "vm/offset_memo.h"

#include <array>
#include <cstdint>
#include <span>
#include <memory>
#include <string>
#include <vector>

namespace vepro::jobs {

enum class Direction { kClimb, kConventional };
enum class Entry { kRamp, kPlunge };

// One entry of a tool sequence: an end mill and the depth below the stock top it cuts to (thesis Table 5-8).
struct SequenceEntry {
  double diameter = 0, depth = 0;  // mm
};

// Everything in millimetres (and mm/min, rpm) as a CAM user gives it; docs/reference/jobs.md, "vepro pocket".
struct PocketOptions {
  double tool_diameter = 0;   // required (the first tool of a sequence)
  double depth = 0;           // required: below the stock top (the deepest entry of a sequence)
  // Several entries: each cuts, at each of its levels, only what the entries before it left (rest machining).
  // Empty: one entry, tool_diameter to depth.
  std::vector<SequenceEntry> sequence;
  double step_down = 0;       // 0: each entry's whole depth in one level
  double stepover = 0;        // distance between passes, mm
  double stepover_fraction = 0;  // > 0: the distance between passes is this fraction of each tool's diameter
  double stock_top = 0;
  double clearance = 2;       // above the stock top: where rapids end
  double safe_z = 0;          // absolute; NaN: stock top + 5
  double allowance = 0;       // stock left on the walls
  bool finish_pass = false;   // one last wall pass at full depth, at the tool radius
  Direction direction = Direction::kClimb;
  Entry entry = Entry::kRamp;
  double ramp_degrees = 3;    // slope of ramped entries
  double counts_per_mm = 1000;
};

struct Pass {
  std::int32_t radius = 0;  // signed offset radius, counts (negative: inside the region)
  // The pass cuts these ranges of its offset curves: all of them, or with rest machining only the parts that
  // reach material the earlier tools left.
  std::uint32_t first_range = 0, end_range = 0;
};
// Elements first..last (inclusive) of a pass' offset curves as GCO returns them (closed loops repeat their first point).
struct Range {
  std::uint32_t first = 0, last = 0;
};
struct Tool {
  double diameter = 0;      // mm
  std::int32_t radius = 0;  // counts
};
// One cutting level of one region, or its finishing pass. Its passes are cut as one curve: the DCU takes their
// loops nearest first, so the tool works down one part of the region before it moves to another.
struct Step {
  std::int32_t z = 0;
  std::uint32_t first_pass = 0, end_pass = 0;
  bool finish = false;
  std::int32_t link_limit = 0;  // SLK for the level: longest link made at depth between its loops, counts
  std::int32_t entry_z = 0;     // SMT: just above the material left (stock top, or the level above): entries ramp below it
  std::int32_t helix_radius = 0;  // SHX: helix entries of this radius (counts); negative: no helix fits, such loops are not cut
};
struct Region {
  std::vector<BaseSet> sets;  // outer contour first, then its islands, oriented for the direction
  Box box;                    // counts
  std::uint32_t first_element = 0, last_element = 0;  // in the base-curve register (closing points included)
};
// One region cut with one tool: the steps of one sequence entry in that region. A tool change comes before the
// first visit of another tool.
struct Visit {
  std::uint32_t region = 0, tool = 0;
  std::uint32_t first_step = 0, end_step = 0;
};

// An outline no tool cuts, for the pictures: a contour or island of a region no tool fits in (at the lowest
// level), or a loop no entry fits at its level when no later entry of the sequence cuts that level of its region.
struct NotCut {
  std::vector<CountPoint> outline;  // closed: the first point is not repeated
  std::int32_t z = 0;               // counts
};

struct PocketPlan {
  std::vector<Region> regions;  // nearest next from the start
  std::vector<Tool> tools;      // distinct diameters of the sequence, in the order they first cut
  std::vector<Visit> visits;    // in cutting order: sequence entry by entry, each over the regions in order
  std::vector<Step> steps;
  std::vector<Pass> passes;
  std::vector<Range> ranges;
  std::vector<std::int32_t> levels;  // cutting levels, counts, top down
  std::int32_t x0 = 0, y0 = 0, safe_z = 0, clearance_z = 0, ramp_per_mille = 0;
  std::vector<std::string> notes;  // what the planner dropped or changed, for stderr and summary.txt
  std::vector<NotCut> not_cut;     // what those notes leave uncut, drawn in the top view and view.html
  // Every offset the planner computed, so the VM running the job (job_files) does not compute them again.
  std::shared_ptr<vm::OffsetMemo> offsets;
};

// Splits the closed sets into connected regions (an even-depth contour with the odd-depth contours directly
// inside it), orients them (climb: contours counter-clockwise, islands clockwise; conventional: the reverse),
// and plans every region: levels from the stock top down, passes at -(R + allowance + k·stepover) until the
// offset vanishes (plus one closing pass nearer the centre when the stepover leaves a gap), an optional finish
// pass, and for every pass the longest link at depth that keeps the tool at least R + allowance − 10 µm from
// every wall (a dry run of the DCU with the same GCO). Regions the tool fits nowhere are named in `notes`.
// A sequence plans each entry in turn; a later entry's passes keep only the ranges whose tool reaches material
// the earlier entries left at that level (a raster of what each step swept), each run extended by the tool
// radius at both ends so it starts and ends in cleared area.
// Throws std::invalid_argument for bad options or a drawing without closed sets.
PocketPlan plan_pocket(std::vector<BaseSet> sets, const PocketOptions& options);

// How far above the material left an entry's straight descent stops and its ramp or helix begins, counts.
inline constexpr std::int32_t kEntryGap = 100;
// The helix radius the planner tries first and the smallest it accepts, as fractions of the tool radius: a
// helix much smaller than the tool would leave the centre of a non-centre-cutting end mill on uncut material.
inline constexpr double kHelixRadius = 0.5, kMinHelixRadius = 0.25;

// Whether the DCU can enter the closed loop (at its Z, descending from `top`) without plunging: a ramp along it,
// or a helix of `helix_radius` (SHX) whose circle keeps `clearance` from every wall. A loop no entry fits is
// left uncut (for a smaller tool of a sequence).
bool can_enter(std::span<const std::array<std::int32_t, periph::kMaxAxis>> loop, std::int32_t top, std::int32_t ramp_per_mille,
               std::int32_t helix_radius, const Walls& walls, double clearance);

}  // namespace vepro::jobs
