// A profile job folder: the planned path as three ΔY10 images, its layout, the generic profile program and the run.
#pragma once

#include "job_files.h"
#include "profile_plan.h"

#include <ostream>

namespace vepro::jobs {

// Writes the job folder as write_pocket_job does: base.csv (the region the tool centre may cut in, for
// `vepro check JOB/`; none for --side on), path-x/y/z.dy10, layout.vasm, job.vasm (examples/profiling/profile.vasm),
// job.vbin, stream.csv, job.ngc, job.json, the plots, view.html and summary.txt; checks the stream against the
// walls. Throws JobOptionError for a stream over settings.max_memory, std::runtime_error naming a file.
JobResult write_profile_job(const ProfilePlan& plan, const ProfileOptions& options, const JobSettings& settings, std::ostream& log);

// The generic profile program (examples/profiling/profile.vasm), compiled into vepro.
extern const char* const kProfileProgram;

}  // namespace vepro::jobs
