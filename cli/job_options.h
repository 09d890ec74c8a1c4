// What the job commands (`vepro pocket`, `vepro finish`) share: the job folder, machine and SVG options, the end check.
#pragma once

#include "drawing/svg_import.h"
#include "jobs/job_files.h"

#include <CLI/CLI.hpp>

#include <filesystem>
#include <optional>
#include <string>

namespace vepro::cli {

// How a drawing given to a job command is imported (as `vepro import` does).
// --size and --scale are 0 when not given (1:1); --strokes is outline, centerline or ignore.
struct SvgInput {
  double size = 0, scale = 0, step_um = drawing::ImportOptions{}.step_um;
  std::string strokes = "outline";  // its value when the options are added is the default shown
};

// The import mode --strokes names.
drawing::Strokes strokes_of(const std::string& name);

// -o,--output: the job folder, which may not be standard output.
void add_job_folder_option(CLI::App& sub, std::string& output);

// --feed, --plunge-feed, --rapid-feed, --spindle, --gcode-tolerance and the tool number (`tool_option`: its name
// differs by command; nullptr: the command declares its own).
void add_machine_options(CLI::App& sub, jobs::JobSettings& job, const char* feed_help, const char* plunge_help,
                         const char* tool_option);

// --size, --scale, --strokes and --step.
void add_svg_options(CLI::App& sub, SvgInput& svg, const char* size_help, const char* step_help);

// The import options of `svg`, warnings printed as <input>:line:column: warning: ...
drawing::ImportOptions import_options(const SvgInput& svg, const std::string& input, double counts_per_mm);

// Prints <input>:line:column: error: ... for a drawing that cannot be imported.
void print_svg_error(const std::string& input, const drawing::SvgError& e);

// The job's folder is `output`, its name the input's stem.
void place_job(jobs::JobSettings& job, const std::string& output, const std::string& input);

// The stream a command reads and the job it belongs to: a job folder (its stream.csv and job.json, which must be
// there) or a stream file (with the job.json beside it, if there is one).
struct JobInput {
  std::string stream;                        // the stream CSV to read
  std::filesystem::path folder;              // where it lies (its job.json, base.csv)
  std::optional<jobs::JobDescription> job;   // its job.json
};

// The input resolved as above; nullopt with the error printed (`vepro <command>: error: FILE: key 'k': why`) for
// a folder without job.json or a job.json that cannot be read.
std::optional<JobInput> job_input(const char* command, const std::string& input);

// A job folder is written into a temporary sibling and renamed over its name at the end, so a failed or
// interrupted job leaves no half-written folder, and a job written over an older one leaves none of its files.
class StagedJobFolder {
 public:
  StagedJobFolder() = default;
  StagedJobFolder(const StagedJobFolder&) = delete;
  StagedJobFolder& operator=(const StagedJobFolder&) = delete;
  ~StagedJobFolder();  // removes the temporary folder unless it was committed

  // Checks `output` and makes the temporary folder; kExitOk, or the exit code after printing why: kExitUsage
  // for an output that is not a folder, or a folder that is neither empty nor a vepro job folder (it is never
  // deleted); kExitInputError for a missing parent or one that cannot be written, with the system's reason.
  int stage(const char* command, const std::string& output);
  const std::filesystem::path& dir() const { return staged_; }
  // Puts the folder in place of `output` (an older job there is replaced whole); kExitOk or kExitInputError.
  int commit(const char* command);

 private:
  std::filesystem::path output_, staged_;
};

// After SIGINT or SIGTERM: says so (the staged folder is removed) and returns 130 or 143.
int interrupted_job(const char* command);

// kExitOk, or kExitInternal with why when the written job's stream fails the safe-motion check.
int job_exit_code(const char* command, const jobs::JobResult& result, const jobs::JobSettings& job);

}  // namespace vepro::cli
