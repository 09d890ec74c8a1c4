// `vepro pocket`: a user's SVG drawing to a safe, machine-ready pocketing job folder in one command (docs/cases.md).
#include "command.h"
#include "input_file.h"
#include "job_options.h"

#include "jobs/pocket_plan.h"

#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

namespace {

using namespace vepro;

struct PocketArgs {
  std::string input, output, stepover = "0.5", direction = "climb", entry = "ramp";
  cli::SvgInput svg;
  jobs::PocketOptions plan;
  jobs::JobSettings job;
};

// "0.5" is a fraction of the tool diameter, "2.5mm" a distance.
double stepover_mm(const std::string& text, double tool_diameter) {
  const bool mm = text.size() > 2 && text.compare(text.size() - 2, 2, "mm") == 0;
  double v = 0;
  std::istringstream in(mm ? text.substr(0, text.size() - 2) : text);
  if (!(in >> v) || !in.eof() || !(v > 0))
    throw std::invalid_argument("--stepover " + text + ": expected a fraction of the tool diameter (0.5) or a distance (2.5mm)");
  if (!mm && v > 1) throw std::invalid_argument("--stepover " + text + ": a fraction of the tool diameter is at most 1 (write 2.5mm for a distance)");
  return mm ? v : v * tool_diameter;
}

int run_pocket(PocketArgs& a) {
  using namespace vepro::cli;
  std::ifstream in;
  if (!open_input(in, "pocket", a.input)) return kExitInputError;
  std::ostringstream text;
  text << in.rdbuf();
  std::vector<cases::BaseSet> sets;
  try {
    a.plan.stepover = stepover_mm(a.stepover, a.plan.tool_diameter);
    if (a.direction != "climb" && a.direction != "conventional")
      throw std::invalid_argument("--direction " + a.direction + ": expected climb or conventional");
    a.plan.direction = a.direction == "climb" ? jobs::Direction::kClimb : jobs::Direction::kConventional;
    if (a.entry != "ramp" && a.entry != "plunge") throw std::invalid_argument("--entry " + a.entry + ": expected ramp or plunge");
    a.plan.entry = a.entry == "ramp" ? jobs::Entry::kRamp : jobs::Entry::kPlunge;
    if (!(a.job.feed > 0) || !(a.job.plunge_feed > 0)) throw std::invalid_argument("--feed and --plunge-feed must be positive mm/min");
    sets = cases::import_svg(text.str(), import_options(a.svg, a.input, a.plan.counts_per_mm));
  } catch (const cases::SvgError& e) {
    print_svg_error(a.input, e);
    return kExitInputError;
  } catch (const std::invalid_argument& e) {
    std::cerr << "vepro pocket: error: " << e.what() << '\n';
    return kExitUsage;
  }
  jobs::PocketPlan plan;
  try {
    plan = jobs::plan_pocket(std::move(sets), a.plan);
  } catch (const std::invalid_argument& e) {
    std::cerr << "vepro pocket: error: " << a.input << ": " << e.what() << '\n';
    return kExitInputError;
  }
  for (const std::string& note : plan.notes) std::cerr << "vepro pocket: warning: " << a.input << ": " << note << '\n';
  place_job(a.job, a.output, a.input);
  jobs::JobResult result;
  try {
    result = jobs::write_pocket_job(plan, a.plan, a.job, std::cerr);
  } catch (const std::exception& e) {
    std::cerr << "vepro pocket: error: " << e.what() << '\n';
    return kExitInputError;
  }
  return job_exit_code("pocket", result, a.job);
}

vepro::cli::RegisterCommand reg{62, [](CLI::App& app, int& rc) {
  static PocketArgs a;
  a.plan.safe_z = std::numeric_limits<double>::quiet_NaN();
  auto* sub = app.add_subcommand("pocket", "Pocket a drawing's filled regions: an SVG to a safe job folder (stream, G-code, plots)");
  sub->add_option("drawing", a.input, "SVG drawing; its filled regions are pocketed")->required();
  cli::add_job_folder_option(*sub, a.output);
  sub->add_option("--tool-diameter", a.plan.tool_diameter, "end mill diameter, mm")->required();
  sub->add_option("--depth", a.plan.depth, "pocket depth below the stock top, mm")->required();
  sub->add_option("--step-down", a.plan.step_down, "depth per level, mm (default: the whole depth)");
  sub->add_option("--stepover", a.stepover, "distance between passes: a fraction of the tool diameter or a distance like 2.5mm")->capture_default_str();
  sub->add_option("--stock-top", a.plan.stock_top, "Z of the stock top, mm")->capture_default_str();
  sub->add_option("--clearance", a.plan.clearance, "height above the stock top where rapids end, mm")->capture_default_str();
  sub->add_option("--safe-z", a.plan.safe_z, "absolute Z of rapid travel, start and end, mm (default: stock top + 5)");
  sub->add_option("--allowance", a.plan.allowance, "stock left on the walls, mm")->capture_default_str();
  sub->add_flag("--finish-pass", a.plan.finish_pass, "one last wall pass at full depth, at the tool radius");
  sub->add_option("--direction", a.direction, "climb or conventional (spindle clockwise, M3)")->capture_default_str();
  sub->add_option("--entry", a.entry, "ramp: straight down to just above the material left, then down along the level's first loop at --ramp-angle, a helix (radius a quarter to half the tool's) where a ramp does not fit, and a loop neither fits is not cut (named on stderr and in summary.txt), never plunged; plunge: straight down at the plunge feed (centre-cutting tools only)")->capture_default_str();
  sub->add_option("--ramp-angle", a.plan.ramp_degrees, "slope of ramped entries, degrees")->capture_default_str();
  cli::add_machine_options(*sub, a.job, "cutting feed, mm/min (G-code F)", "feed of descents (plunges and ramps), mm/min", "--tool");
  cli::add_svg_options(*sub, a.svg, "scale the drawing so its larger extent is this many mm (default: 1:1, as vepro import)",
                       "sampling step along the drawing, micrometres");
  sub->callback([&rc] { rc = run_pocket(a); });
}};

}  // namespace
