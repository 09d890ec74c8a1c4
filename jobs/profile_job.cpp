// Writing a profile job: the path's ΔY10 images and layout, the walls for the check, the run and its outputs.
#include "profile_job.h"
#include "job_budget.h"

#include "dy10/container.h"
#include "dy10/dy10.h"
#include "export/counted.h"

#include <cerrno>
#include <climits>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace vepro::jobs {

JobResult write_profile_job(const ProfilePlan& plan, const ProfileOptions& o, const JobSettings& settings, std::ostream& log) {
  namespace fs = std::filesystem;
  check_budget(profile_setpoints(plan), settings.max_memory, "the profile's path");
  std::error_code ec;
  fs::create_directories(settings.dir, ec);
  if (ec) throw std::runtime_error(settings.dir.string() + ": cannot create the job folder: " + ec.message());
  if (!plan.walls.empty()) {  // what `vepro check JOB/` takes as the walls: the region the tool centre may cut in
    const fs::path file = settings.dir / "base.csv";
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    drawing::write_base_csv(out, plan.walls);
    out.close();
    if (!out) throw std::runtime_error(file.string() + ": write failed: " + std::strerror(errno));
  }
  // The three images DDY loads: one piece per loop, a separator row (periph::kPieceSeparator) between them.
  std::array<std::vector<std::int64_t>, 3> axes;
  std::size_t points = 0;
  for (std::size_t k = 0; k < plan.pieces.size(); ++k) {
    if (k > 0)
      for (auto& a : axes) a.push_back(INT32_MIN);
    for (const auto& p : plan.pieces[k])
      for (int a = 0; a < 3; ++a) axes[static_cast<std::size_t>(a)].push_back(p[static_cast<std::size_t>(a)]);
    points += plan.pieces[k].size();
  }
  std::array<std::size_t, 3> bytes{};
  static constexpr const char* kNames[3] = {"path-x.dy10", "path-y.dy10", "path-z.dy10"};
  for (std::size_t a = 0; a < 3; ++a) {
    const std::vector<std::uint32_t> words = dy10::encode_auto(axes[a]);
    dy10::write_word_file(settings.dir / kNames[a], words);
    bytes[a] = 4 * words.size();
  }
  const std::uint32_t px = 32, py = px + static_cast<std::uint32_t>(bytes[0]), pz = py + static_cast<std::uint32_t>(bytes[1]);
  const std::uint32_t code = pz + static_cast<std::uint32_t>(bytes[2]);
  std::ostringstream layout;
  layout << "; Memory layout of a profile job, written by `vepro profile` (docs/reference/jobs.md, \"vepro profile\").\n"
         << "; " << output::counted(plan.loops.size(), "loop", "loops") << ", " << output::counted(plan.levels.size(), "level", "levels")
         << ", " << output::counted(points, "path point", "path points") << ".\n"
         << "X0              EQU 0x0\nY0              EQU 0x4\nSafeZ           EQU 0x8\nClearZ          EQU 0xC\n"
         << "Spindle         EQU 0x10\nPathX           EQU " << px << "\nPathY           EQU " << py << "\nPathZ           EQU " << pz
         << "\nCodeOrigin      EQU " << code << "\n"
         << "        DATA     X0, " << plan.x0 << ", " << plan.y0 << ", " << plan.safe_z << ", " << plan.clearance_z << ", "
         << spindle_word(settings) << "\n"
         << "        DY10FILE PathX, \"path-x.dy10\"\n        DY10FILE PathY, \"path-y.dy10\"\n        DY10FILE PathZ, \"path-z.dy10\"\n";

  const Walls walls(plan.walls, o.tool_diameter / 2 * o.counts_per_mm);
  JobFolder folder;
  folder.program = kProfileProgram;
  folder.layout = layout.str();
  folder.check.stock_top = o.stock_top;
  folder.check.clearance = o.clearance;
  folder.check.safe_z = plan.safe_z / o.counts_per_mm;
  folder.check.tool_diameter = o.tool_diameter;
  folder.check.counts_per_mm = o.counts_per_mm;
  folder.check.walls = plan.walls.empty() ? nullptr : &walls;
  static constexpr const char* kSide[3] = {"outside", "inside", "on"};
  std::ostringstream head;
  head << "job " << settings.name << ": profile " << kSide[static_cast<int>(o.side)] << ", "
       << output::counted(plan.loops.size(), "loop", "loops") << ", " << output::counted(plan.levels.size(), "level", "levels") << ", tool "
       << o.tool_diameter << " mm, " << (o.direction == Direction::kClimb ? "climb" : "conventional");
  if (o.tabs > 0) head << ", " << o.tabs << " tabs per loop " << plan.tab_width << " mm wide, " << plan.tab_height << " mm high";
  head << "\n";
  folder.summary = head.str();
  folder.notes = plan.notes;
  folder.base_points = points;
  folder.compressed_bytes = bytes[0] + bytes[1] + bytes[2];
  const double floor_z = plan.levels.back();
  for (const ProfileLoop& loop : plan.loops) {  // the tool centre's loop, drawn on the final depth
    auto& curve = folder.base_curves.emplace_back();
    for (const CountPoint& p : loop.path) curve.push_back({double(p.x), double(p.y), floor_z});
    curve.push_back(curve.front());
  }
  folder.description.kind = "profile";
  folder.description.tools = {{settings.tool, o.tool_diameter, "flat", o.depth}};
  folder.description.entry = "ramp";
  folder.description.plunge_entries_allowed = false;
  return run_job_folder(folder, settings, log);
}

}  // namespace vepro::jobs
