// `vepro check`: a setpoint stream against the safe-motion rules (and, with the base sets, against gouges).
#include "command.h"
#include "file_options.h"
#include "input_file.h"
#include "job_options.h"
#include "number_option.h"

#include "export/counted.h"
#include "export/stream_csv.h"
#include "jobs/check.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>

namespace {

using namespace vepro;

struct CheckArgs {
  std::string input, base, tools;
  jobs::CheckOptions options;
  // The options a job.json gives when they are not on the command line.
  CLI::Option *stock_top = nullptr, *clearance = nullptr, *safe_z = nullptr, *base_option = nullptr, *tool_diameter = nullptr,
              *tools_option = nullptr, *allow_plunge = nullptr, *cpm = nullptr;
};

// The job's values for the options not given; a pocket job's walls are its base.csv, at its smallest tool's radius.
void take_job_values(CheckArgs& a, const cli::JobInput& input) {
  const jobs::JobDescription& job = *input.job;
  if (a.stock_top->count() == 0) a.options.stock_top = job.stock_top;
  if (a.clearance->count() == 0) a.options.clearance = job.clearance;
  if (a.safe_z->count() == 0) a.options.safe_z = job.safe_z;
  if (a.cpm->count() == 0) a.options.counts_per_mm = job.counts_per_mm;
  if (a.allow_plunge->count() == 0) a.options.allow_plunge = job.plunge_entries_allowed;
  if (job.kind != "pocket") return;
  if (a.tool_diameter->count() == 0) {
    a.options.tool_diameter = job.tools.front().diameter;
    for (const jobs::JobTool& t : job.tools) a.options.tool_diameter = std::min(a.options.tool_diameter, t.diameter);
  }
  // A sequence: each row against the tool in the spindle, unless a diameter or tools are typed.
  if (a.tools_option->count() == 0 && a.tool_diameter->count() == 0 && job.tools.size() > 1)
    for (const jobs::JobTool& t : job.tools) a.options.tool_diameters.emplace_back(t.number, t.diameter);
  if (a.base_option->count() == 0) a.base = (input.folder / "base.csv").string();
}

// base.csv (set,x,y; a set is closed when its last point repeats its first) back into sets.
std::vector<drawing::BaseSet> read_base(std::istream& in, const std::string& name) {
  std::string line;
  if (!std::getline(in, line) || line.rfind("set,x,y", 0) != 0) throw std::runtime_error(name + ":1: expected the header set,x,y");
  std::vector<drawing::BaseSet> sets;
  long previous = -1;
  for (std::size_t number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    long set = 0, x = 0, y = 0;
    char c1 = 0, c2 = 0;
    std::istringstream row(line);
    if (!(row >> set >> c1 >> x >> c2 >> y) || c1 != ',' || c2 != ',' || set < previous || set > previous + 1 ||
        std::abs(x) > INT32_MAX || std::abs(y) > INT32_MAX)
      throw std::runtime_error(name + ":" + std::to_string(number) + ": expected set,x,y with sets numbered 0, 1, ... in order");
    if (set != previous) sets.emplace_back(), previous = set;
    sets.back().points.push_back({static_cast<std::int32_t>(x), static_cast<std::int32_t>(y)});
  }
  for (drawing::BaseSet& s : sets)
    if (s.points.size() > 2 && s.points.front() == s.points.back()) s.points.pop_back(), s.closed = true;
  return sets;
}

// --tools 1:6,2:4,3:2: tool number and diameter of each tool of a sequence.
std::vector<std::pair<std::uint32_t, double>> read_tools(const std::string& text) {
  std::vector<std::pair<std::uint32_t, double>> tools;
  std::istringstream in(text);
  for (std::string entry; std::getline(in, entry, ',');) {
    std::istringstream e(entry);
    unsigned number = 0;
    double diameter = 0;
    char colon = 0;
    if (!(e >> number >> colon >> diameter) || colon != ':' || !e.eof() || number > 63 || !(diameter > 0 && std::isfinite(diameter)))
      throw std::invalid_argument("--tools " + text + ": expected NUMBER:DIAMETER entries (1:6,2:4), tool numbers 0..63");
    tools.emplace_back(number, diameter);
  }
  return tools;
}

int run_check(CheckArgs& a) {
  using namespace vepro::cli;
  const std::optional<JobInput> input = job_input("check", a.input);
  if (!input) return kExitInputError;
  if (input->job) take_job_values(a, *input);
  a.input = input->stream;
  std::ifstream in;
  if (!open_input(in, "check", a.input)) return kExitInputError;
  std::vector<jobs::Setpoint> stream;
  std::vector<drawing::BaseSet> base;
  std::optional<jobs::Walls> walls;
  try {
    stream = jobs::read_setpoints(in);
    if (!a.tools.empty()) a.options.tool_diameters = read_tools(a.tools);
    if (!a.base.empty()) {
      if (!(a.options.tool_diameter > 0) && a.options.tool_diameters.empty()) throw std::invalid_argument("--base needs --tool-diameter or --tools");
      if (!(a.options.tool_diameter > 0)) a.options.tool_diameter = a.options.tool_diameters.front().second;
      std::ifstream b;
      if (!open_input(b, "check", a.base)) return kExitInputError;
      base = read_base(b, a.base);
      walls.emplace(base, a.options.tool_diameter / 2 * a.options.counts_per_mm);
      a.options.walls = &*walls;
    }
  } catch (const output::StreamCsvError& e) {
    std::cerr << a.input << ':' << e.line << ": error: " << e.what() << '\n';
    return kExitInputError;
  } catch (const std::invalid_argument& e) {
    std::cerr << "vepro check: error: " << e.what() << '\n';
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "vepro check: error: " << e.what() << '\n';
    return kExitInputError;
  }
  const jobs::CheckReport report = jobs::check_stream(stream, a.options);
  std::cout << a.input << ": " << jobs::describe(report) << '\n';
  for (const std::string& v : report.violations) std::cout << a.input << ": violation: " << v << '\n';
  if (report.violation_count > report.violations.size())
    std::cout << a.input << ": ... and " << report.violation_count - report.violations.size() << " more\n";
  std::cout << a.input << ": " << (report.ok() ? "passed" : vepro::output::counted(report.violation_count, "violation", "violations")) << '\n';
  return report.ok() ? kExitOk : kExitInputError;
}

vepro::cli::RegisterCommand reg{66, [](CLI::App& app, int& rc) {
  static CheckArgs a;
  a.options.safe_z = std::numeric_limits<double>::quiet_NaN();
  auto* sub = app.add_subcommand("check", "Check a setpoint stream for safe motion (rapids, start/end height, gouges, plunges into material); exit 1 on a violation");
  cli::add_input(*sub, "stream", a.input,
                 "stream CSV as vepro run writes it, or a job folder (its stream.csv); a job.json there gives the defaults "
                 "of the options below (and a pocket job's base.csv and tool diameters)")
      ->required();
  a.stock_top = cli::add_number(*sub, "--stock-top", a.options.stock_top, "Z of the stock top", cli::ranges::z_mm());
  a.clearance = cli::add_number(*sub, "--clearance", a.options.clearance, "clearance plane above the stock top", cli::ranges::clearance_mm());
  a.safe_z = cli::add_number(*sub, "--safe-z", a.options.safe_z, "absolute Z the stream must start and end at or above (default: the clearance plane)",
                             cli::ranges::height_mm());
  a.base_option = cli::add_input(*sub, "--base", a.base, "base.csv of a pocketing job: no cut below the stock top outside it or nearer than the tool radius - 10 um to a wall");
  a.tool_diameter = cli::add_number(*sub, "--tool-diameter", a.options.tool_diameter, "tool diameter (with --base; also how far a cut reaches when judging what material a descent meets)",
                                    cli::ranges::tool_diameter_mm());
  a.allow_plunge = sub->add_flag("--allow-plunge", a.options.allow_plunge,
                                 "straight descents into material are allowed (a centre-cutting tool, or a job made with --entry plunge)");
  a.tools_option = sub->add_option("--tools", a.tools,
                                   "NUMBER:DIAMETER,... of a tool sequence (1:6,2:4): each row is checked against the tool in the spindle (the plc column's tool)");
  a.cpm = cli::add_number(*sub, "--cpm", a.options.counts_per_mm, "counts per mm of the stream", cli::ranges::counts_per_mm());
  sub->callback([&rc] { rc = run_check(a); });
}};

}  // namespace
