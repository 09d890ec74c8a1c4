// Writing a profile job: the plan as a path job with the profile's walls, outlines and summary line.
#include "profile_job.h"

#include "export/counted.h"

#include <sstream>

namespace vepro::jobs {

JobResult write_profile_job(const ProfilePlan& plan, const ProfileOptions& o, const JobSettings& settings, std::ostream& log) {
  PathJob job;
  job.kind = "profile";
  static constexpr const char* kSide[3] = {"outside", "inside", "on"};
  std::ostringstream head;
  head << "job " << settings.name << ": profile " << kSide[static_cast<int>(o.side)] << ", "
       << output::counted(plan.loops.size(), "loop", "loops") << ", " << output::counted(plan.levels.size(), "level", "levels") << ", tool "
       << o.tool_diameter << " mm, " << (o.direction == Direction::kClimb ? "climb" : "conventional");
  if (o.tabs > 0) head << ", " << o.tabs << " tabs per loop " << plan.tab_width << " mm wide, " << plan.tab_height << " mm high";
  head << "\n";
  job.head = head.str();
  job.pieces = plan.pieces;
  job.walls = plan.walls;
  for (const ProfileLoop& loop : plan.loops) {  // the tool centre's loop
    BaseSet set;
    set.closed = true, set.points = loop.path;
    job.outlines.push_back(std::move(set));
  }
  job.notes = plan.notes;
  job.x0 = plan.x0, job.y0 = plan.y0, job.safe_z = plan.safe_z, job.clearance_z = plan.clearance_z;
  job.floor_z = plan.levels.back(), job.levels = static_cast<std::int32_t>(plan.levels.size());
  job.tool_diameter = o.tool_diameter, job.depth = o.depth, job.stock_top = o.stock_top, job.clearance = o.clearance;
  job.counts_per_mm = o.counts_per_mm;
  return write_path_job(job, settings, log);
}

}  // namespace vepro::jobs
