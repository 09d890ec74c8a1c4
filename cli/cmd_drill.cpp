// `vepro drill`: a drawing's circles up to a diameter drilled at their centres, in pecks if asked, to a safe job folder (docs/reference/jobs.md).
#include "command.h"
#include "drawing_job.h"
#include "job_options.h"
#include "number_option.h"

#include "jobs/drill_plan.h"
#include "jobs/job_budget.h"

#include <cmath>
#include <iostream>
#include <limits>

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
  return cli::run_drawing_job(
      "drill", a.input, a.output, a.svg, a.plan.counts_per_mm, a.job,
      [&a](const std::vector<drawing::BaseSet>& sets) { return jobs::plan_drill(sets, a.plan); },
      [&a](const jobs::DrillPlan& plan) { return jobs::write_drill_job(plan, a.plan, a.job, std::cerr); });
}

vepro::cli::RegisterCommand reg{66, [](CLI::App& app, int& rc) {
  static DrillArgs a;
  a.plan.safe_z = std::numeric_limits<double>::quiet_NaN();
  auto* sub = app.add_subcommand("drill", "Drill a drawing's circles up to a diameter at their centres: a drawing to a safe job folder");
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
