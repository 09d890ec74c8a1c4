// A profile job folder: the planned loops written as a path job (path_job.h) with the profile's walls and summary.
#pragma once

#include "path_job.h"
#include "profile_plan.h"

#include <ostream>

namespace vepro::jobs {

// Writes the job folder (write_path_job): base.csv is the region the tool centre may cut in, for
// `vepro check JOB/` (none for --side on). Throws as write_path_job.
JobResult write_profile_job(const ProfilePlan& plan, const ProfileOptions& options, const JobSettings& settings, std::ostream& log);

}  // namespace vepro::jobs
