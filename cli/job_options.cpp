// The options and checks shared by the job commands (job_options.h).
#include "job_options.h"

#include "command.h"

#include <filesystem>
#include <iostream>
#include <map>

namespace vepro::cli {

void add_job_folder_option(CLI::App& sub, std::string& output) {
  sub.add_option("-o,--output", output, "job folder (created): job.vasm, layout.vasm, job.vbin, stream.csv, job.ngc, plots, summary.txt")
      ->required()
      ->check(CLI::Validator([](const std::string& s) { return s == "-" ? std::string("a job is a folder, not standard output") : std::string(); }, "FOLDER"));
}

void add_machine_options(CLI::App& sub, jobs::JobSettings& job, const char* feed_help, const char* plunge_help) {
  sub.add_option("--feed", job.feed, feed_help)->capture_default_str();
  sub.add_option("--plunge-feed", job.plunge_feed, plunge_help)->capture_default_str();
  sub.add_option("--rapid-feed", job.rapid_feed, "the machine's rapid rate, mm/min: only for the time estimate")->capture_default_str();
  sub.add_option("--spindle", job.spindle_rpm, "spindle speed, rpm (S, M3); 0: no spindle words")->check(CLI::Range(0, 16777215))->capture_default_str();
  sub.add_option("--tool", job.tool, "tool number (T n M6), 0..63; 0: no tool change")->check(CLI::Range(0, 63))->capture_default_str();
}

void add_svg_options(CLI::App& sub, SvgInput& svg, const char* size_help, const char* step_help) {
  auto* size = sub.add_option("--size", svg.size, size_help);
  sub.add_option("--scale", svg.scale, "the drawing's physical size times this (as vepro import)")->excludes(size);
  const std::map<std::string, cases::Strokes> strokes{
      {"ignore", cases::Strokes::ignore}, {"outline", cases::Strokes::outline}, {"centerline", cases::Strokes::centerline}};
  std::string shown;
  for (const auto& [name, value] : strokes)
    if (value == svg.strokes) shown = name;
  sub.add_option("--strokes", svg.strokes, "stroked elements: outline (material), centerline (open sets) or ignore (as vepro import)")
      ->transform(CLI::CheckedTransformer(strokes))
      ->default_str(shown);
  sub.add_option("--step", svg.step_um, step_help)->capture_default_str();
}

cases::ImportOptions import_options(const SvgInput& svg, const std::string& input, double counts_per_mm) {
  cases::ImportOptions import;
  import.size_mm = svg.size;
  import.scale = svg.scale;
  import.strokes = svg.strokes;
  import.warn = [input](const cases::SvgWarning& w) {
    std::cerr << input << ':' << w.where.line << ':' << w.where.column << ": warning: " << w.message << '\n';
  };
  import.counts_per_mm = counts_per_mm;
  import.step_um = svg.step_um;
  return import;
}

void print_svg_error(const std::string& input, const cases::SvgError& e) {
  std::cerr << input << ':' << e.where.line << ':' << e.where.column << ": error: " << e.what() << '\n';
}

void place_job(jobs::JobSettings& job, const std::string& output, const std::string& input) {
  job.dir = output;
  job.name = std::filesystem::path(input).stem().string();
}

int job_exit_code(const char* command, const jobs::JobResult& result, const jobs::JobSettings& job) {
  if (result.check.ok()) return kExitOk;
  std::cerr << "vepro " << command << ": error: the job's stream fails the safe-motion check (" << result.check.violation_count
            << " violations, see " << (job.dir / "summary.txt").string() << "): this is a bug in vepro, please report\n";
  return kExitInternal;
}

}  // namespace vepro::cli
