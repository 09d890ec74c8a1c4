// The 2.5D pocketing cases of thesis §5.7 (Rabbit, Flower): orientation, clearing radius, offset and level tables.
#pragma once

#include "case_files.h"
#include "drawing/svg_import.h"

#include <string>
#include <vector>

namespace vepro::cases {

// One machining sequence of Table 5-8: a tool at a depth below the workpiece top.
struct PocketSequence {
  double tool_diameter_mm;
  double depth_mm;
};

// Twice the signed area of a closed set (shoelace, counts²): positive when counter-clockwise (y up).
double twice_signed_area(const drawing::BaseSet& set);

// Puts the set of largest area first (the outer boundary, set 0 as in thesis Fig. 5-1), counter-clockwise, and
// every island clockwise, so the pocket is on the left of travel everywhere. AMOBS itself takes the even-odd
// interior whatever the order (negative radius = inside); the fixed order makes the case files canonical.
void orient_for_pocketing(std::vector<drawing::BaseSet>& sets);

// Largest distance from a pocket point (inside set 0, outside every island) to the nearest curve, in counts,
// estimated on a grid of `grid` x `grid` points (error below one grid spacing).
double clearing_radius(const std::vector<drawing::BaseSet>& sets, int grid = 200);

struct PocketLevel {
  std::int32_t z;          // tool tip height, counts
  std::size_t end;         // one past this level's last entry in the offset table
  double tool_diameter_mm;
};
struct PocketPlan {
  std::vector<std::int32_t> offsets;  // negative offset radii, counts, level after level
  std::vector<PocketLevel> levels;
};

// The first tool at a depth clears the pocket: passes at r = -(R, 2R, 3R, ...) (stepover = tool radius R) until
// the tool reaches the clearing radius. A later, smaller tool at the same depth machines the rest the larger
// one left in the corners: passes at -(R, 2R, ...) short of the previous tool's radius.
PocketPlan plan_pocketing(const std::vector<PocketSequence>& sequences, double clearing_radius_counts,
                          double top_z_mm);

// The case folder: base (set,x,y), bcur (x,y: the sets as the VM loads them, see docs/design/cases.md),
// offsets (index,r), levels (level,z,end,tool_diameter_um), initial (x0,y0,z0,zup). The drawing is centred on a 300 x 200 x 20 mm workpiece whose corner is the origin.
CaseData make_pocketing_case(const std::string& name, std::vector<drawing::BaseSet> sets,
                             const std::vector<PocketSequence>& sequences);

// Table 5-8: the Rabbit's four and the Flower's six sequences.
std::vector<PocketSequence> rabbit_sequences();
std::vector<PocketSequence> flower_sequences();

}  // namespace vepro::cases
