// What a setpoint stream is made of: the kind of each move (cut, rapid, entry), its runs and levels, and its
// lengths; the plots and the 3D viewer select and label by these.
#pragma once

#include "stream_csv.h"

#include <cstdint>
#include <vector>

namespace vepro::output {

// The kind of the move that ends at a setpoint: rapid by its flag; a run of feed moves going down in Z that begins
// after a rapid or after at least three level moves (the floor of the level above) is an entry (plunge, ramp or
// helix), with up to two level moves inside it when it goes on down; every other feed move cuts (a finishing
// sweep going down hill after climbing cuts).
enum class MoveKind : std::uint8_t { kCut = 0, kRapid = 1, kPlunge = 2 };
std::vector<MoveKind> move_kinds(const std::vector<StreamPoint>& stream);  // [0] is kRapid: no move ends there

// The stream carries no pass index, so runs and levels are defined by what it holds: a run is a maximal stretch of
// feed moves between rapid moves (a retract-separated piece of cutting; the planner's offset passes linked at depth
// make one run: "pass" is kept for those), its level the rank of its lowest Z among the runs' lowest Zs, from the
// top (level 1 is the highest). Numbers are 1-based as `vepro plot --pass N / --level N` and the viewer show them.
struct StreamParts {
  std::vector<std::uint32_t> run_of;  // per setpoint: the run of the move ending there, 0 for rapids and setpoint 0
  struct Run {
    std::size_t first = 0, last = 0;  // setpoints whose moves make the run (the move into `first` is its first)
    std::uint32_t level = 0;
    float lowest_z = 0;  // counts
  };
  std::vector<Run> runs;       // runs[n - 1] is run n
  std::vector<float> level_z;  // level_z[n - 1]: the lowest Z of level n, counts, descending
};
StreamParts split_parts(const std::vector<StreamPoint>& stream);

// Lengths of the moves ending at the setpoints `keep` selects (all when empty), in mm.
struct StreamFigures {
  std::size_t setpoints = 0;
  double cutting_mm = 0, rapid_mm = 0;  // plunge-entries count as cutting
};
StreamFigures measure(const std::vector<StreamPoint>& stream, double counts_per_mm, const std::vector<bool>& keep = {});

}  // namespace vepro::output
