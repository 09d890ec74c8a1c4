// `vepro finish`: a user's XZ profile (CSV or SVG) swept along Y into a safe zig-zag finishing job folder (docs/cases.md).
#include "command.h"
#include "input_file.h"
#include "job_options.h"

#include "jobs/finish_job.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

namespace {

using namespace vepro;

struct FinishArgs {
  std::string input, output, shape = "ball";
  cli::SvgInput svg;
  jobs::FinishOptions plan;
  jobs::JobSettings job;
};

// A CSV profile: header x,z (mm), one point per row.
std::vector<cases::CountPoint> read_profile_csv(std::istream& in, const std::string& name, double cpm) {
  std::string line;
  if (!std::getline(in, line) || (line != "x,z" && line != "x,z\r")) throw std::runtime_error(name + ":1: expected the header x,z (millimetres)");
  std::vector<cases::CountPoint> points;
  for (std::size_t number = 2; std::getline(in, line); ++number) {
    if (line.empty() || line == "\r") continue;
    std::istringstream row(line);
    double x = 0, z = 0;
    char comma = 0;
    if (!(row >> x >> comma >> z) || comma != ',' || !std::isfinite(x) || !std::isfinite(z) || std::fabs(x * cpm) > 2e9 || std::fabs(z * cpm) > 2e9)
      throw std::runtime_error(name + ":" + std::to_string(number) + ": expected x,z in millimetres");
    points.push_back({static_cast<std::int32_t>(std::lround(x * cpm)), static_cast<std::int32_t>(std::lround(z * cpm))});
  }
  return points;
}

int run_finish(FinishArgs& a) {
  using namespace vepro::cli;
  std::ifstream in;
  if (!open_input(in, "finish", a.input)) return kExitInputError;
  std::vector<cases::CountPoint> profile;
  try {
    if (a.shape != "ball" && a.shape != "flat") throw std::invalid_argument("--tool-shape " + a.shape + ": expected ball or flat");
    a.plan.shape = a.shape == "ball" ? jobs::ToolShape::kBall : jobs::ToolShape::kFlat;
    const bool svg = a.input.size() > 4 && a.input.compare(a.input.size() - 4, 4, ".svg") == 0;
    if (svg) {
      std::ostringstream text;
      text << in.rdbuf();
      const auto sets = cases::import_svg(text.str(), import_options(a.svg, a.input, a.plan.counts_per_mm));  // the drawing's y becomes the profile's z
      const auto open = std::find_if(sets.begin(), sets.end(), [](const cases::BaseSet& s) { return !s.closed; });
      if (open == sets.end())
        throw std::runtime_error(a.input + ": no open path to take as the profile (a stroked path, with --strokes centerline)");
      if (sets.size() > 1) std::cerr << "vepro finish: warning: " << a.input << ": the first open path is the profile, " << sets.size() - 1 << " other sets are ignored\n";
      profile = open->points;
    } else {
      profile = read_profile_csv(in, a.input, a.plan.counts_per_mm);
    }
  } catch (const cases::SvgError& e) {
    print_svg_error(a.input, e);
    return kExitInputError;
  } catch (const std::invalid_argument& e) {
    std::cerr << "vepro finish: error: " << e.what() << '\n';
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "vepro finish: error: " << e.what() << '\n';
    return kExitInputError;
  }
  place_job(a.job, a.output, a.input);
  jobs::JobResult result;
  try {
    result = jobs::write_finish_job(std::move(profile), a.plan, a.job, std::cerr);
  } catch (const std::invalid_argument& e) {
    std::cerr << "vepro finish: error: " << a.input << ": " << e.what() << '\n';
    return kExitInputError;
  } catch (const std::exception& e) {
    std::cerr << "vepro finish: error: " << e.what() << '\n';
    return kExitInputError;
  }
  return job_exit_code("finish", result, a.job);
}

vepro::cli::RegisterCommand reg{63, [](CLI::App& app, int& rc) {
  static FinishArgs a;
  a.svg.strokes = cases::Strokes::centerline;
  a.plan.stock_top = std::numeric_limits<double>::quiet_NaN();
  a.plan.safe_z = std::numeric_limits<double>::quiet_NaN();
  auto* sub = app.add_subcommand("finish", "Finish a surface: an XZ profile swept along Y in zig-zag passes, to a safe job folder");
  sub->add_option("profile", a.input, "the profile: CSV with header x,z in mm, or an SVG whose first open set (a stroked path, --strokes centerline) is it, y up = z")->required();
  cli::add_job_folder_option(*sub, a.output);
  sub->add_option("--tool-diameter", a.plan.tool_diameter, "tool diameter, mm")->required();
  sub->add_option("--tool-shape", a.shape, "ball (the centre path is the profile offset by the radius) or flat")->capture_default_str();
  sub->add_option("--length", a.plan.length, "length of the sweep along Y, mm")->required();
  sub->add_option("--stepover", a.plan.stepover, "largest distance between passes along Y, mm")->required();
  sub->add_option("--stock-top", a.plan.stock_top, "Z of the stock top, mm (default: the profile's highest point)");
  sub->add_option("--clearance", a.plan.clearance, "height above the stock top where rapids end, mm")->capture_default_str();
  sub->add_option("--safe-z", a.plan.safe_z, "absolute Z of rapid travel, start and end, mm (default: stock top + 5)");
  cli::add_machine_options(*sub, a.job, "cutting feed, mm/min", "feed of descents, mm/min");
  cli::add_svg_options(*sub, a.svg, "SVG profile: scale so its larger extent is this many mm (default: 1:1, as vepro import)",
                       "SVG profile: sampling step, micrometres");
  sub->callback([&rc] { rc = run_finish(a); });
}};

}  // namespace
