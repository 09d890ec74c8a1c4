// `vepro pocket`: a user's SVG drawing to a safe, machine-ready pocketing job folder in one command (docs/cases.md).
#include "command.h"
#include "file_options.h"
#include "input_file.h"
#include "job_options.h"
#include "number_option.h"

#include "jobs/pocket_plan.h"

#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

namespace {

using namespace vepro;

constexpr int kMaxLevels = 10000;

struct PocketArgs {
  std::string input, output, direction = "climb", entry = "ramp";
  cli::Quantity stepover{0.5, false};
  cli::SvgInput svg;
  jobs::PocketOptions plan;
  jobs::JobSettings job;
};

// --stepover: a bare number is a fraction of the tool diameter, one written with mm a distance.
cli::NumberRange stepover_range() {
  cli::NumberRange r = cli::real(0.01, 1, "of the tool diameter");
  r.suffix = "mm", r.suffix_min = 0.001, r.suffix_max = 100, r.suffix_unit = "mm";
  return r;
}

int run_pocket(PocketArgs& a) {
  using namespace vepro::cli;
  std::ifstream in;
  if (!open_input(in, "pocket", a.input)) return kExitInputError;
  std::ostringstream text;
  text << in.rdbuf();
  std::vector<cases::BaseSet> sets;
  try {
    a.plan.stepover = a.stepover.suffixed ? a.stepover.value : a.stepover.value * a.plan.tool_diameter;
    a.plan.direction = a.direction == "climb" ? jobs::Direction::kClimb : jobs::Direction::kConventional;
    a.plan.entry = a.entry == "ramp" ? jobs::Entry::kRamp : jobs::Entry::kPlunge;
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
  cli::add_input(*sub, "drawing", a.input, "SVG drawing; its filled regions are pocketed")->required();
  cli::add_job_folder_option(*sub, a.output);
  cli::add_number(*sub, "--tool-diameter", a.plan.tool_diameter, "end mill diameter", cli::ranges::tool_diameter_mm())->required();
  cli::add_number(*sub, "--depth", a.plan.depth, "pocket depth below the stock top", cli::real(0.001, 1000, "mm"))->required();
  cli::add_number(*sub, "--step-down", a.plan.step_down, "depth per level (default: the whole depth)", cli::real(0.001, 1000, "mm"));
  cli::add_quantity(*sub, "--stepover", a.stepover, "distance between passes: a fraction of the tool diameter (0.5) or a distance (2.5mm)",
                    stepover_range(), "0.5");
  cli::add_number(*sub, "--stock-top", a.plan.stock_top, "Z of the stock top", cli::ranges::z_mm());
  cli::add_number(*sub, "--clearance", a.plan.clearance, "height above the stock top where rapids end", cli::ranges::clearance_mm());
  cli::add_number(*sub, "--safe-z", a.plan.safe_z, "absolute Z of rapid travel, start and end (default: stock top + 5)", cli::ranges::height_mm());
  cli::add_number(*sub, "--allowance", a.plan.allowance, "stock left on the walls", cli::real(0, 100, "mm"));
  sub->add_flag("--finish-pass", a.plan.finish_pass, "one last wall pass at full depth, at the tool radius");
  cli::add_choice(*sub, "--direction", a.direction, "climb or conventional (spindle clockwise, M3)", {"climb", "conventional"});
  cli::add_choice(*sub, "--entry", a.entry, "ramp (down along the level's first pass, in laps on short loops) or plunge (straight, centre-cutting tools)",
                  {"ramp", "plunge"});
  cli::add_number(*sub, "--ramp-angle", a.plan.ramp_degrees, "slope of ramped entries", cli::real(0.1, 45, "degrees"));
  cli::add_machine_options(*sub, a.job, "cutting feed (G-code F)", "feed of descents (plunges and ramps)", "--tool");
  cli::add_svg_options(*sub, a.svg, "scale the drawing so its larger extent is this many mm (default: 1:1, as vepro import)",
                       "sampling step along the drawing");
  // Levels are depth / step-down: a level per micrometre of a metre-deep pocket is no job (checked before any work).
  cli::after_parse(*sub, [] {
    if (a.plan.step_down > 0 && a.plan.depth / a.plan.step_down > kMaxLevels)
      cli::refuse("pocket", "--step-down", cli::default_text_of(a.plan.step_down),
                  "makes " + std::to_string(std::llround(std::ceil(a.plan.depth / a.plan.step_down))) + " levels of --depth " +
                      cli::default_text_of(a.plan.depth) + ", more than " + std::to_string(kMaxLevels));
    const double stepover_mm = a.stepover.suffixed ? a.stepover.value : a.stepover.value * a.plan.tool_diameter;
    if (a.stepover.suffixed && stepover_mm > a.plan.tool_diameter)
      cli::refuse("pocket", "--stepover", cli::default_text_of(stepover_mm) + "mm",
                  "exceeds --tool-diameter " + cli::default_text_of(a.plan.tool_diameter) + " (material would stay between passes)");
    if (!std::isnan(a.plan.safe_z) && a.plan.safe_z < a.plan.stock_top + a.plan.clearance)
      cli::refuse("pocket", "--safe-z", cli::default_text_of(a.plan.safe_z),
                  "must lie at or above the clearance plane, --stock-top + --clearance = " + cli::default_text_of(a.plan.stock_top + a.plan.clearance) + " mm");
  });
  sub->callback([&rc] { rc = run_pocket(a); });
}};

}  // namespace
