// Finishing jobs (thesis Table 5-3 for a user's own profile): an XZ profile swept along Y in zig-zag passes.
#pragma once

#include "job_files.h"

#include <vector>

namespace vepro::jobs {

enum class ToolShape { kBall, kFlat };

struct FinishOptions {
  double tool_diameter = 0;  // mm, required
  ToolShape shape = ToolShape::kBall;
  double length = 0;         // mm along Y, required
  double stepover = 0;       // mm between passes, required
  double stock_top = 0;      // mm; NaN: the profile's highest point
  double clearance = 2;      // mm above the stock top
  double safe_z = 0;         // mm absolute; NaN: stock top + 5
  double counts_per_mm = 1000;
};

// The tool-tip path over the profile (x ascending, z in counts): a ball tool's centre is the profile offset by
// the radius (GCO's own offset, run by the program on the profile shifted down by the radius, so the offset is
// the tip); a flat tool's tip is the highest profile point under its bottom face. Writes the job folder as
// write_pocket_job does (base.csv is set,x,z) and checks its stream. Throws JobOptionError (job_budget.h) for bad options
// or a stream over settings.max_memory, std::invalid_argument for a profile that is not a curve over x.
JobResult write_finish_job(std::vector<CountPoint> profile, const FinishOptions& options, const JobSettings& settings,
                           std::ostream& log);

// The generic finishing program (examples/finishing/finishing.vasm), compiled into vepro.
extern const char* const kFinishingProgram;

}  // namespace vepro::jobs
