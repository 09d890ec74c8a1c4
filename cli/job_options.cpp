// The options and checks shared by the job commands (job_options.h).
#include "job_options.h"

#include "command.h"
#include "file_error.h"
#include "interrupt.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>

namespace vepro::cli {

void add_job_folder_option(CLI::App& sub, std::string& output) {
  sub.add_option("-o,--output", output, "job folder: job.vasm, layout.vasm, job.vbin, stream.csv, job.ngc, plots, summary.txt; written whole, it replaces an earlier job folder (never another folder); its parent must exist")
      ->required()
      ->check(CLI::Validator([](const std::string& s) { return s == "-" ? std::string("a job is a folder, not standard output") : std::string(); }, "FOLDER"));
}

void add_machine_options(CLI::App& sub, jobs::JobSettings& job, const char* feed_help, const char* plunge_help,
                         const char* tool_option) {
  sub.add_option("--feed", job.feed, feed_help)->capture_default_str();
  sub.add_option("--plunge-feed", job.plunge_feed, plunge_help)->capture_default_str();
  sub.add_option("--rapid-feed", job.rapid_feed, "the machine's rapid rate, mm/min: only for the time estimate")->capture_default_str();
  sub.add_option("--spindle", job.spindle_rpm, "spindle speed, rpm (S, M3); 0: no spindle words")->check(CLI::Range(0, 16777215))->capture_default_str();
  sub.add_option(tool_option, job.tool, "tool number (T n M6), 0..63; 0: no tool change")->check(CLI::Range(0, 63))->capture_default_str();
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

namespace {

namespace fs = std::filesystem;

// What every job folder holds, whichever command wrote it: a folder with these may be replaced.
bool is_job_folder(const fs::path& dir) {
  std::error_code ec;
  for (const char* file : {"job.vasm", "layout.vasm", "summary.txt"})
    if (!fs::is_regular_file(dir / file, ec)) return false;
  return true;
}

// `.NAME.vepro-WHAT-PID` beside `output`: hidden, and never one a user's folder is called.
fs::path sibling(const fs::path& output, const char* what) {
  return output.parent_path() / ("." + output.filename().string() + ".vepro-" + what + "-" + std::to_string(::getpid()));
}

}  // namespace

StagedJobFolder::~StagedJobFolder() {
  std::error_code ec;
  if (!staged_.empty()) fs::remove_all(staged_, ec);
}

int StagedJobFolder::stage(const char* command, const std::string& output) {
  auto refuse = [command, &output](int code, const std::string& why) {
    std::cerr << "vepro " << command << ": error: -o " << output << ": " << why << '\n';
    return code;
  };
  output_ = fs::path(output).lexically_normal();
  if (output_.filename().empty()) output_ = output_.parent_path();  // "job/" names the folder "job"
  if (output_.filename() == "." || output_.filename() == "..") return refuse(kExitUsage, "name the job folder itself");
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(output_, ec);
  if (fs::exists(status)) {
    if (!fs::is_directory(status)) return refuse(kExitUsage, "exists and is not a folder");
    if (!fs::is_empty(output_, ec) && !is_job_folder(output_))
      return refuse(kExitUsage, "is a folder but not a vepro job folder (no job.vasm, layout.vasm, summary.txt): it is left as it is");
  }
  const fs::path parent = output_.parent_path().empty() ? fs::path(".") : output_.parent_path();
  struct stat parent_status {};
  const int parent_error = ::stat(parent.c_str(), &parent_status) != 0 ? errno : S_ISDIR(parent_status.st_mode) ? 0 : ENOTDIR;
  if (parent_error != 0)  // missing parents are not made, as no other output makes them
    return refuse(kExitInputError, "the folder it goes in, " + parent.string() + ": " + errno_text(parent_error));
  staged_ = sibling(output_, "new");
  fs::remove_all(staged_, ec);  // left by a process of the same id that was killed
  if (!fs::create_directory(staged_, ec) || ec) {
    staged_.clear();
    return refuse(kExitInputError, "cannot create the job folder: " + ec.message());
  }
  return kExitOk;
}

int StagedJobFolder::commit(const char* command) {
  std::error_code ec;
  const fs::path old = sibling(output_, "old");
  const bool replacing = fs::exists(fs::symlink_status(output_, ec));
  ec.clear();  // a missing output is no error here
  bool moved_aside = false;
  if (replacing) {
    fs::remove_all(old, ec);  // left by a killed process of the same id
    fs::rename(output_, old, ec);
    moved_aside = !ec;
  }
  if (!ec) fs::rename(staged_, output_, ec);
  if (ec) {
    std::cerr << "vepro " << command << ": error: -o " << output_.string() << ": cannot put the job folder in place: " << ec.message() << '\n';
    std::error_code ignored;
    if (moved_aside) fs::rename(old, output_, ignored);  // the older job stays as it was
    return kExitInputError;
  }
  staged_.clear();
  if (replacing) fs::remove_all(old, ec);
  return kExitOk;
}

int interrupted_job(const char* command) {
  std::cerr << "vepro " << command << ": interrupted by " << interrupt_name() << ": no job folder written\n";
  return interrupt_exit_code();
}

int job_exit_code(const char* command, const jobs::JobResult& result, const jobs::JobSettings& job) {
  if (result.check.ok()) return kExitOk;
  std::cerr << "vepro " << command << ": error: the job's stream fails the safe-motion check (" << result.check.violation_count
            << " violations, see " << (job.dir / "summary.txt").string() << "): this is a bug in vepro, please report\n";
  return kExitInternal;
}

}  // namespace vepro::cli
