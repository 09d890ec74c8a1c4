// A job folder: the layout, program, image, stream, G-code, plots and summary of a planned pocketing job.
#pragma once

#include "check.h"
#include "job_json.h"
#include "pocket_plan.h"

#include "export/progress.h"

#include <array>
#include <atomic>
#include <filesystem>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace vepro::jobs {

struct JobSettings {
  std::filesystem::path dir;
  std::string name = "job";        // used in titles
  double feed = 1000;              // mm/min, cutting moves
  double plunge_feed = 300;        // mm/min, descents (plunges, ramps)
  double rapid_feed = 5000;        // mm/min, only for the time estimate (the machine's G0 rate)
  std::uint32_t spindle_rpm = 0;   // 0: no spindle words
  std::uint32_t tool = 0;          // 0: no tool change
  double gcode_tolerance = 0.005;  // mm: how far job.ngc's path may lie from a setpoint (export/gcode.h)
  std::string post = "linuxcnc";   // job.ngc's dialect (export/post/post.h)
  std::string gcode_units = "mm";  // job.ngc's units: mm or inch
  bool line_numbers = false;       // job.ngc's N words
  std::string tool_library;        // the vepro.toml the job took values from ("" none; jobs/tool_library.h)
  std::vector<std::string> library_values;  // which: "tool 3: feed", "machine: post", ...
  // The number of each tool of a sequence (PocketPlan::tools); empty: `tool` for one tool, 1, 2, ... for several.
  std::vector<std::uint32_t> tool_numbers;
  bool plots = true;
  const std::atomic<bool>* cancel = nullptr;  // raised: the job's run stops (vm::MachineOptions::cancel)
  output::JobProgress* progress = nullptr;    // the stages and the run's setpoints reported there (none: silent)
  double expected_setpoints = 0;              // the run's estimated stream (its percent); 0: a count
  std::uint64_t max_memory = 0;               // bytes the job may take (job_budget.h); 0: no budget
};

// The time estimate's machine: every move accelerates from rest and stops again at this rate, mm/s²; a move ends
// where the path turns by more than kCornerDegrees.
inline constexpr double kAcceleration = 500, kCornerDegrees = 20;

struct JobResult {
  CheckReport check;
  std::size_t base_points = 0, base_bytes = 0, compressed_bytes = 0, image_bytes = 0, stream_setpoints = 0;
  double minutes = 0;  // estimated machining time at the feeds, with accelerations (kAcceleration)
  std::vector<std::pair<std::string, double>> stage_seconds;  // CPU time of each stage, for the benchmark
};

// What a job folder runs: the generic program, its layout, the check of its stream and the head of its summary.
struct JobFolder {
  std::string program, layout;
  CheckOptions check;        // also gives the G-code's clearance plane and counts per mm
  std::string summary;       // first lines of summary.txt
  std::vector<std::string> notes;
  std::size_t base_points = 0, compressed_bytes = 0;
  vm::OffsetMemo* offsets = nullptr;  // the planner's offsets, handed to the VM (none: it computes them)
  std::vector<std::vector<std::array<double, 3>>> base_curves;  // counts: the part outline in the top view and view.html
  std::vector<std::vector<std::array<double, 3>>> not_cut;      // counts, closed: what no tool cuts, drawn there too
  // job.json's kind, tools, entry and allowance; run_job_folder adds the heights, feeds, spindle and tolerance
  // from the check options and the settings.
  JobDescription description;
};

// Writes layout.vasm and job.vasm into settings.dir, assembles them in process (job.vbin, job.lst), runs the
// image on one kernel (stream.csv), checks the stream, writes job.ngc, job.json, the plots, view.html and
// summary.txt.
JobResult run_job_folder(const JobFolder& folder, const JobSettings& settings, std::ostream& log);

// base.csv (set,x,<second_axis>) and the two ΔY10 images bcur-x.dy10 and bcur-<second_axis>.dy10 of the sets
// (a set's points are (x, second axis)); creates the folder.
struct Files {
  std::size_t base_points = 0;               // as loaded: closed sets repeat their first point
  std::array<std::size_t, 2> image_bytes{};  // of the two images
};
Files write_base(const std::string& second_axis, const std::vector<BaseSet>& sets, const std::filesystem::path& dir);

// The PLC word of the job's spindle and tool.
std::uint32_t spindle_word(const JobSettings& settings);
// The PLC word of a spindle speed (clockwise when running, 0: stopped) with a tool in the spindle.
std::uint32_t plc_word(std::uint32_t rpm, std::uint32_t tool);
// The number of each of the plan's tools (JobSettings::tool_numbers); throws std::invalid_argument when the
// count differs from the plan's tools.
std::vector<std::uint32_t> tool_numbers(const PocketPlan& plan, const JobSettings& settings);

// Writes into settings.dir: base.csv (set,x,y counts), bcur-x.dy10 / bcur-y.dy10, layout.vasm, job.vasm (the
// generic pocketing program), job.vbin and job.lst (assembled in process), stream.csv (run on one kernel),
// job.ngc, job.json, the plots (job-{top,iso,front}.{svg,png}), the 3D viewer (view.html) and summary.txt; checks the stream (check_stream with the
// walls) and returns the report. Throws std::runtime_error naming the file or the assembler diagnostics.
JobResult write_pocket_job(const PocketPlan& plan, const PocketOptions& options, const JobSettings& settings,
                           std::ostream& log);

// The generic pocketing program (examples/pocketing/pocketing.vasm), compiled into vepro.
extern const char* const kPocketingProgram;

}  // namespace vepro::jobs
