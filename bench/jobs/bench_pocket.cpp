// Times `vepro pocket` (import, plan, job folder without plots; CPU and wall time, CPU per stage) per drawing, and compares retracts and rapid length
// with the planned links at depth against the same job with none (SLK 0: a retract before every loop); first the thesis's
// Rabbit and Flower tool sequences (Table 5-8) with their memory, tool changes, G-code and coverage.
#include "amobs/keep_memory.h"
#include "jobs/coverage.h"
#include "jobs/job_files.h"
#include "jobs/pocket_plan.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace vepro;

namespace {

struct Drawing {
  std::string name;
  fs::path file;
  double size_mm, tool_mm;
};

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream t;
  t << in.rdbuf();
  return t.str();
}

// The thesis's sequence jobs (Tables 5-7, 5-8) at 350 mm/min and 2000 rpm, each in a child process so its peak
// memory is its own.
struct SequenceJob {
  std::string name;
  double size_mm;
  std::vector<jobs::SequenceEntry> sequence;
  double thesis_minutes;
  long thesis_lines;
};

void run_sequence(const SequenceJob& job, const fs::path& drawing, const fs::path& out) {
  std::fflush(stdout);
  const pid_t child = fork();
  if (child != 0) {
    int status = 0;
    waitpid(child, &status, 0);
    return;
  }
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  drawing::ImportOptions import;
  import.size_mm = job.size_mm;
  import.counts_per_mm = 1000;
  import.step_um = 100;
  jobs::PocketOptions o;
  o.sequence = job.sequence;
  o.tool_diameter = job.sequence.front().diameter;
  for (const jobs::SequenceEntry& e : job.sequence) o.depth = std::max(o.depth, e.depth);
  o.stepover_fraction = 0.5;
  o.stock_top = 20;
  o.safe_z = std::numeric_limits<double>::quiet_NaN();
  jobs::JobSettings s;
  s.plots = false;
  s.feed = s.plunge_feed = 350;
  s.spindle_rpm = 2000;
  s.dir = out / (job.name + "-sequence");
  std::ostringstream log;
  const jobs::PocketPlan plan = jobs::plan_pocket(drawing::import_svg(read(drawing), import), o);
  const double plan_seconds = double(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  const jobs::JobResult result = jobs::write_pocket_job(plan, o, s, log);
  const double cpu = double(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  long lines = 0, g0 = 0, changes = 0;
  std::ifstream ngc(s.dir / "job.ngc");
  for (std::string line; std::getline(ngc, line); ++lines) {
    g0 += line.rfind("G0 ", 0) == 0;
    changes += line.find(" M6") != std::string::npos;
  }
  std::ifstream csv(s.dir / "stream.csv");
  const std::vector<jobs::Setpoint> stream = jobs::read_setpoints(csv);
  std::vector<std::pair<std::uint32_t, double>> tools;
  const std::vector<std::uint32_t> numbers = jobs::tool_numbers(plan, s);
  for (std::size_t t = 0; t < plan.tools.size(); ++t) tools.emplace_back(numbers[t], plan.tools[t].diameter);
  const jobs::Coverage coverage = jobs::measure_coverage(plan, stream, tools, 1000);
  std::printf("%-8s %7.3f %7.3f %7.0f %8zu %7ld %6ld %9ld %12.1f %8.3f %6s   (thesis: %.0f min, %ld NC lines)\n", job.name.c_str(), cpu, wall,
              double(usage.ru_maxrss) / 1024, result.stream_setpoints, changes, g0, lines, result.minutes, 100 * coverage.fraction(),
              result.check.ok() ? "ok" : "FAIL", job.thesis_minutes, job.thesis_lines);
  // Each entry cuts one level, at its depth: the smallest tool of the entries at a level is the one whose reach counts.
  std::string levels = "    cut (%) at each level, of the reach of the smallest tool cutting there, by the setpoints at that level:";
  for (std::int32_t z : plan.levels) {
    double smallest = 0;
    for (const jobs::SequenceEntry& e : job.sequence)
      if (std::lround((o.stock_top - e.depth) * 1000) == z && (smallest == 0 || e.diameter < smallest)) smallest = e.diameter;
    // A level no step cuts (its entries found nothing left: the cuts below it cleared it) has nothing to measure.
    const bool cut = std::any_of(plan.steps.begin(), plan.steps.end(), [&](const jobs::Step& st) { return st.z == z; });
    char cell[80];
    if (cut)
      std::snprintf(cell, sizeof cell, " Z %.2f (%g mm): %.3f", z / 1000.0, smallest,
                    100 * jobs::measure_level_coverage(plan, stream, tools, 1000, z, smallest).fraction());
    else
      std::snprintf(cell, sizeof cell, " Z %.2f: no step", z / 1000.0);
    levels += cell;
  }
  std::printf("%s\n", levels.c_str());
  std::string stages = "    import+plan " + std::to_string(plan_seconds).substr(0, 5);
  for (const auto& [stage, t] : result.stage_seconds) stages += ", " + stage + " " + std::to_string(t).substr(0, 5);
  std::printf("%s\n", stages.c_str());
  std::fflush(stdout);
  _exit(0);
}

}  // namespace

int main(int argc, char** argv) {
  amobs::keep_freed_memory();
  const fs::path out = argc > 1 ? fs::path(argv[1]) : fs::temp_directory_path() / "vepro-bench-pocket";
  const fs::path rabbit = fs::path(VEPRO_SOURCE_DIR) / "examples/cases/rabbit/rabbit.svg";
  // The case's size, and FreeCAD's reference job of ../shared/CAM-NOTES.md (the same drawing at 100 mm, 6 mm tool,
  // 1.5 mm step-down to 3 mm, stepover 50 %: 33 retracts, 26 with "keep tool down").
  std::vector<Drawing> drawings{{"rabbit", rabbit, 244.1, 6}, {"rabbit-100mm", rabbit, 100, 6}};
  const fs::path flower = fs::path(VEPRO_SOURCE_DIR) / "examples/cases/flower/flower.svg";
  std::printf("%-8s %7s %7s %7s %8s %7s %6s %9s %12s %8s %6s\n", "sequence", "cpu (s)", "wall", "MB", "setpts", "changes", "G0",
              "NC lines", "est. (min)", "cut (%)", "check");
  run_sequence({"rabbit", 244.1, {{6, 2.5}, {4, 2.5}, {2, 2.5}, {2, 3.5}}, 320, 117123}, rabbit, out);
  run_sequence({"flower", 189.4, {{6, 2}, {4, 2}, {2, 1}, {2, 2.5}, {4, 3.5}, {2, 3.5}}, 420, 191626}, flower, out);
  std::printf("(cut: of what the smallest tool can reach at the final depth, the share the stream swept there)\n\n");
  const fs::path mdi = fs::path(VEPRO_CORPUS_DIR) / "mdi_svg" / "svg";
  for (const char* icon : {"anchor", "apple", "bell", "bike", "car", "cat", "cloud", "cog", "fire", "fish", "flower",
                           "heart", "home", "key", "leaf", "lock", "phone", "puzzle", "rabbit", "star"})
    drawings.push_back({std::string("mdi/") + icon, mdi / (std::string(icon) + ".svg"), 100, 3});
  std::printf("%-14s %7s %7s %8s %6s | %9s %12s | %9s %12s\n", "drawing", "cpu (s)", "wall", "setpts", "check", "retracts",
              "rapid (mm)", "retracts", "rapid (mm)");
  std::printf("%-14s %7s %7s %8s %6s | %22s | %22s\n", "", "", "", "", "", "planned links", "no links at depth");
  double total = 0, worst_icon = 0;
  for (const Drawing& d : drawings) {
    if (!fs::exists(d.file)) {
      std::printf("%-14s missing: run scripts/fetch-corpus.sh\n", d.name.c_str());
      return 1;
    }
    jobs::PocketOptions o;
    o.tool_diameter = d.tool_mm;
    o.depth = 3;
    o.step_down = 1.5;
    o.stepover = d.tool_mm / 2;
    o.safe_z = std::numeric_limits<double>::quiet_NaN();
    jobs::JobSettings s;
    s.plots = false;
    std::ostringstream log;
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpu_start = std::clock();
    drawing::ImportOptions import;
    import.size_mm = d.size_mm;
    import.counts_per_mm = 1000;
    import.step_um = 100;
    jobs::PocketPlan plan;
    double import_seconds = 0, plan_seconds = 0;
    try {
      const auto sets = drawing::import_svg(read(d.file), import);
      const std::clock_t imported = std::clock();
      import_seconds = double(imported - cpu_start) / CLOCKS_PER_SEC;
      plan = jobs::plan_pocket(sets, o);
      plan_seconds = double(std::clock() - imported) / CLOCKS_PER_SEC;
    } catch (const std::exception& e) {
      std::printf("%-14s refused: %s\n", d.name.c_str(), e.what());
      continue;
    }
    s.dir = out / (d.name + "-planned");
    const jobs::JobResult planned = jobs::write_pocket_job(plan, o, s, log);
    const double seconds = double(std::clock() - cpu_start) / CLOCKS_PER_SEC;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    jobs::PocketPlan always = plan;
    for (jobs::Step& step : always.steps) step.link_limit = 0;
    s.dir = out / (d.name + "-retract");
    const jobs::JobResult retract = jobs::write_pocket_job(always, o, s, log);
    total += seconds;
    if (d.name.starts_with("mdi/")) worst_icon = std::max(worst_icon, seconds);
    std::printf("%-14s %7.3f %7.3f %8zu %6s | %9zu %12.0f | %9zu %12.0f\n", d.name.c_str(), seconds, wall, planned.stream_setpoints,
                planned.check.ok() && retract.check.ok() ? "ok" : "FAIL", planned.check.retracts, planned.check.rapid_mm,
                retract.check.retracts, retract.check.rapid_mm);
    std::string stages = "    import " + std::to_string(import_seconds).substr(0, 5) + ", plan " + std::to_string(plan_seconds).substr(0, 5);
    for (const auto& [stage, t] : planned.stage_seconds) stages += ", " + stage + " " + std::to_string(t).substr(0, 5);
    if (plan.offsets)
      stages += ", offsets " + std::to_string(plan.offsets->misses()) + " computed, " + std::to_string(plan.offsets->hits()) + " reused";
    std::printf("%s\n", stages.c_str());
    // Entries (docs/design/jobs.md): straight plunges into material, and the entries' travel above the material left.
    std::printf("    entries: %zu, %zu plunges, %.1f mm in air (%.2f %% of the cut), estimated %.1f min\n", planned.check.entries,
                planned.check.plunges, planned.check.entry_air_mm, 100 * planned.check.entry_air_mm / planned.check.cutting_mm,
                planned.minutes);
  }
  std::printf("total %.3f s CPU over %zu drawings; slowest icon %.3f s CPU (stages: CPU seconds)\n", total, drawings.size(), worst_icon);
  return 0;
}
