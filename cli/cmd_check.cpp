// `vepro check`: a setpoint stream against the safe-motion rules (and, with the base sets, against gouges).
#include "command.h"
#include "input_file.h"

#include "cases/stream_csv.h"
#include "jobs/check.h"

#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>

namespace {

using namespace vepro;

struct CheckArgs {
  std::string input, base;
  jobs::CheckOptions options;
};

// base.csv (set,x,y; a set is closed when its last point repeats its first) back into sets.
std::vector<cases::BaseSet> read_base(std::istream& in, const std::string& name) {
  std::string line;
  if (!std::getline(in, line) || line.rfind("set,x,y", 0) != 0) throw std::runtime_error(name + ":1: expected the header set,x,y");
  std::vector<cases::BaseSet> sets;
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
  for (cases::BaseSet& s : sets)
    if (s.points.size() > 2 && s.points.front() == s.points.back()) s.points.pop_back(), s.closed = true;
  return sets;
}

int run_check(CheckArgs& a) {
  using namespace vepro::cli;
  std::ifstream in;
  if (!open_input(in, "check", a.input)) return kExitInputError;
  std::vector<jobs::Setpoint> stream;
  std::vector<cases::BaseSet> base;
  std::optional<jobs::Walls> walls;
  try {
    stream = jobs::read_setpoints(in);
    if (!a.base.empty()) {
      if (!(a.options.tool_diameter > 0)) throw std::invalid_argument("--base needs --tool-diameter");
      std::ifstream b;
      if (!open_input(b, "check", a.base)) return kExitInputError;
      base = read_base(b, a.base);
      walls.emplace(base, a.options.tool_diameter / 2 * a.options.counts_per_mm);
      a.options.walls = &*walls;
    }
  } catch (const cases::StreamCsvError& e) {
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
  std::cout << a.input << ": " << (report.ok() ? "passed" : std::to_string(report.violation_count) + " violations") << '\n';
  return report.ok() ? kExitOk : kExitInputError;
}

vepro::cli::RegisterCommand reg{66, [](CLI::App& app, int& rc) {
  static CheckArgs a;
  a.options.safe_z = std::numeric_limits<double>::quiet_NaN();
  auto* sub = app.add_subcommand("check", "Check a setpoint stream for safe motion (rapids, start/end height, gouges, plunges into material); exit 1 on a violation");
  sub->add_option("stream", a.input, "stream CSV as vepro run writes it")->required();
  sub->add_option("--stock-top", a.options.stock_top, "Z of the stock top, mm")->capture_default_str();
  sub->add_option("--clearance", a.options.clearance, "clearance plane above the stock top, mm")->capture_default_str();
  sub->add_option("--safe-z", a.options.safe_z, "absolute Z the stream must start and end at or above, mm (default: the clearance plane)");
  sub->add_option("--base", a.base, "base.csv of a pocketing job: no cut below the stock top outside it or nearer than the tool radius - 10 um to a wall");
  sub->add_option("--tool-diameter", a.options.tool_diameter,
                  "tool diameter, mm (with --base; also how far a cut reaches when judging what material a descent meets)");
  sub->add_flag("--allow-plunge", a.options.allow_plunge,
                "straight descents into material are allowed (a centre-cutting tool, or a job made with --entry plunge)");
  sub->add_option("--cpm", a.options.counts_per_mm, "counts per mm")->capture_default_str();
  sub->callback([&rc] { rc = run_check(a); });
}};

}  // namespace
