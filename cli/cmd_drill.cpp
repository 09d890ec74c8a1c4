// `vepro drill`: a drawing's circles up to a diameter drilled at their centres, in pecks if asked, to a safe job folder (docs/reference/jobs.md).
#include "command.h"
#include "file_options.h"
#include "input_file.h"
#include "interrupt.h"
#include "job_options.h"
#include "number_option.h"

#include "jobs/drill_plan.h"
#include "jobs/job_budget.h"

#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

namespace {

using namespace vepro;

constexpr int kMaxPecks = 10000;

struct DrillArgs {
  std::string input, output;
  cli::SvgInput svg;
  jobs::DrillOptions plan;
  jobs::JobSettings job;
  cli::MachineOptions machine;
  cli::OneToolOptions given;  // what the tool library may fill
};

int run_drill(DrillArgs& a) {
  using namespace vepro::cli;
  std::ifstream in;
  if (!open_input(in, "drill", a.input)) return kExitInputError;
  StagedJobFolder staged;
  if (const int refused = staged.stage("drill", a.output)) return refused;
  catch_interrupts();
  a.job.cancel = &stop_requested;
  std::ostringstream text;
  text << in.rdbuf();
  std::vector<drawing::BaseSet> sets;
  try {
    sets = drawing::import_drawing(text.str(), import_options(a.svg, a.input, a.plan.counts_per_mm));
  } catch (const drawing::SvgError& e) {
    print_svg_error(a.input, e);
    return kExitInputError;
  }
  jobs::DrillPlan plan;
  try {
    plan = jobs::plan_drill(sets, a.plan);
  } catch (const std::invalid_argument& e) {
    std::cerr << "vepro drill: error: " << a.input << ": " << e.what() << '\n';
    return kExitInputError;
  }
  for (const std::string& note : plan.notes) std::cerr << "vepro drill: warning: " << a.input << ": " << note << '\n';
  place_job(a.job, a.output, a.input);
  a.job.dir = staged.dir();
  jobs::JobResult result;
  try {
    result = jobs::write_drill_job(plan, a.plan, a.job, std::cerr);
  } catch (const jobs::JobOptionError& e) {
    std::cerr << "vepro drill: error: " << e.what() << '\n';
    return kExitUsage;
  } catch (const std::exception& e) {
    if (interrupted()) return interrupted_job("drill");
    std::cerr << "vepro drill: error: " << e.what() << '\n';
    return kExitInputError;
  }
  if (interrupted()) return interrupted_job("drill");
  if (const int failed = staged.commit("drill")) return failed;
  a.job.dir = a.output;
  return job_exit_code("drill", result, a.job);
}

vepro::cli::RegisterCommand reg{66, [](CLI::App& app, int& rc) {
  static DrillArgs a;
  a.plan.safe_z = std::numeric_limits<double>::quiet_NaN();
  auto* sub = app.add_subcommand("drill", "Drill a drawing's circles up to a diameter at their centres: an SVG to a safe job folder");
  cli::add_input(*sub, "drawing", a.input, "SVG, SVGZ or DXF drawing (read by its content); its circles (filled or stroked) up to --max-diameter are drilled")->required();
  cli::add_job_folder_option(*sub, a.output);
  a.given.diameter = cli::add_number(*sub, "--tool-diameter", a.plan.tool_diameter, "the drill's diameter (required unless --tool names a tool of the tool library)",
                                     cli::ranges::tool_diameter_mm());
  cli::add_number(*sub, "--depth", a.plan.depth, "hole depth below the stock top (to the drill's full diameter)", cli::real(0.001, 1000, "mm"))->required();
  cli::add_number(*sub, "--max-diameter", a.plan.max_diameter, "circles up to this diameter (and 0.05 mm over) are holes (default: the drill's)",
                  cli::real(0.01, 1000, "mm"));
  cli::add_number(*sub, "--peck", a.plan.peck, "depth per peck, out to just above the stock between pecks (default: one stroke)",
                  cli::real(0.01, 1000, "mm"));
  a.given.stock_top = cli::add_number(*sub, "--stock-top", a.plan.stock_top, "Z of the stock top", cli::ranges::z_mm());
  a.given.clearance = cli::add_number(*sub, "--clearance", a.plan.clearance, "height above the stock top where rapids end", cli::ranges::clearance_mm());
  a.given.safe_z = cli::add_number(*sub, "--safe-z", a.plan.safe_z, "absolute Z of rapid travel, start and end (default: stock top + 5)", cli::ranges::height_mm());
  a.job.max_memory = jobs::kDefaultJobMemory;
  cli::add_number(*sub, "--max-memory", a.job.max_memory, "bytes the job may take (0: no budget): a job whose stream would need more is refused",
                  cli::whole(0, INT64_MAX, "bytes"));
  a.machine = cli::add_machine_options(*sub, a.job, "feed of moves along the path (G-code F)", "feed of the strokes down", "--tool");
  cli::add_svg_options(*sub, a.svg, "scale the drawing so its larger extent is this many mm (default: 1:1, as vepro import)",
                       "sampling step along the drawing");
  cli::after_parse(*sub, [] {
    cli::apply_one_tool_library("drill", a.machine, a.given, a.input, a.plan.tool_diameter, a.plan.stock_top, a.plan.clearance,
                                a.plan.safe_z, a.job);
    if (a.plan.peck > 0 && a.plan.depth / a.plan.peck > kMaxPecks)
      cli::refuse("drill", "--peck", cli::default_text_of(a.plan.peck),
                  "makes " + std::to_string(std::llround(std::ceil(a.plan.depth / a.plan.peck))) + " pecks of --depth " +
                      cli::default_text_of(a.plan.depth) + ", more than " + std::to_string(kMaxPecks));
    if (!std::isnan(a.plan.safe_z) && a.plan.safe_z < a.plan.stock_top + a.plan.clearance)
      cli::refuse("drill", "--safe-z", cli::default_text_of(a.plan.safe_z),
                  "must lie at or above the clearance plane, --stock-top + --clearance = " + cli::default_text_of(a.plan.stock_top + a.plan.clearance) + " mm");
  });
  sub->callback([&rc] { rc = run_drill(a); });
}};

}  // namespace
