// What the job commands (`vepro pocket`, `vepro finish`) share: the job folder, machine and SVG options, the end check.
#pragma once

#include "cases/svg_import.h"
#include "jobs/job_files.h"

#include <CLI/CLI.hpp>

#include <string>

namespace vepro::cli {

// How a drawing given to a job command is imported (as `vepro import` does).
struct SvgInput {
  double size = 0, scale = 0, step_um = cases::ImportOptions{}.step_um;
  cases::Strokes strokes = cases::Strokes::outline;  // its value when the options are added is the default shown
};

// -o,--output: the job folder, which may not be standard output.
void add_job_folder_option(CLI::App& sub, std::string& output);

// --feed, --plunge-feed, --rapid-feed, --spindle and --tool (the tool number), named alike in every job command.
void add_machine_options(CLI::App& sub, jobs::JobSettings& job, const char* feed_help, const char* plunge_help);

// --size, --scale, --strokes and --step.
void add_svg_options(CLI::App& sub, SvgInput& svg, const char* size_help, const char* step_help);

// The import options of `svg`, warnings printed as <input>:line:column: warning: ...
cases::ImportOptions import_options(const SvgInput& svg, const std::string& input, double counts_per_mm);

// Prints <input>:line:column: error: ... for a drawing that cannot be imported.
void print_svg_error(const std::string& input, const cases::SvgError& e);

// The job's folder is `output`, its name the input's stem.
void place_job(jobs::JobSettings& job, const std::string& output, const std::string& input);

// kExitOk, or kExitInternal with why when the written job's stream fails the safe-motion check.
int job_exit_code(const char* command, const jobs::JobResult& result, const jobs::JobSettings& job);

}  // namespace vepro::cli
