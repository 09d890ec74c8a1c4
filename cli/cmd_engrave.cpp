// `vepro engrave`: the tool centre along a drawing's paths (stroke centre lines, outlines) to a depth, to a safe job folder (docs/reference/jobs.md).
#include "command.h"
#include "drawing_job.h"
#include "job_options.h"
#include "number_option.h"

#include "jobs/engrave_plan.h"
#include "jobs/job_budget.h"

#include <cmath>
#include <iostream>
#include <limits>

namespace {

using namespace vepro;

constexpr int kMaxLevels = 10000;

struct EngraveArgs {
  std::string input, output;
  cli::SvgInput svg;
  jobs::EngraveOptions plan;
  jobs::JobSettings job;
  cli::MachineOptions machine;
  cli::OneToolOptions given;  // what the tool library may fill
};

int run_engrave(EngraveArgs& a) {
  return cli::run_drawing_job(
      "engrave", a.input, a.output, a.svg, a.plan.counts_per_mm, a.job,
      [&a](const std::vector<drawing::BaseSet>& sets) { return jobs::plan_engrave(sets, a.plan); },
      [&a](const jobs::EngravePlan& plan) { return jobs::write_engrave_job(plan, a.plan, a.job, std::cerr); });
}

vepro::cli::RegisterCommand reg{65, [](CLI::App& app, int& rc) {
  static EngraveArgs a;
  a.plan.safe_z = std::numeric_limits<double>::quiet_NaN();
  auto* sub = app.add_subcommand("engrave", "Engrave along a drawing's paths (stroke centre lines and outlines) to a depth: a drawing to a safe job folder");
  cli::add_input(*sub, "drawing", a.input, "SVG, SVGZ or DXF drawing (read by its content); its stroked paths (centre lines, a DXF's open chains) and filled outlines are engraved")->required();
  cli::add_job_folder_option(*sub, a.output);
  cli::add_number(*sub, "--depth", a.plan.depth, "engraving depth below the stock top", cli::real(0.001, 1000, "mm"))->required();
  a.given.diameter = cli::add_number(*sub, "--tool-diameter", a.plan.tool_diameter, "the cut's width at --depth (a V-bit's there, an end mill's diameter) (required unless --tool names a tool of the tool library)",
                                     cli::ranges::tool_diameter_mm());
  cli::add_number(*sub, "--step-down", a.plan.step_down, "depth per level (default: the whole depth)", cli::real(0.001, 1000, "mm"));
  cli::add_number(*sub, "--ramp-angle", a.plan.ramp_degrees, "slope of the descent along the path, level to level", cli::real(0.1, 45, "degrees"));
  a.given.stock_top = cli::add_number(*sub, "--stock-top", a.plan.stock_top, "Z of the stock top", cli::ranges::z_mm());
  a.given.clearance = cli::add_number(*sub, "--clearance", a.plan.clearance, "height above the stock top where rapids end", cli::ranges::clearance_mm());
  a.given.safe_z = cli::add_number(*sub, "--safe-z", a.plan.safe_z, "absolute Z of rapid travel, start and end (default: stock top + 5)", cli::ranges::height_mm());
  a.job.max_memory = jobs::kDefaultJobMemory;
  cli::add_number(*sub, "--max-memory", a.job.max_memory, "bytes the job may take (0: no budget): a job whose stream would need more is refused",
                  cli::whole(0, INT64_MAX, "bytes"));
  a.machine = cli::add_machine_options(*sub, a.job, "cutting feed (G-code F)", "feed of descents (ramps)", "--tool");
  a.svg.strokes = "centerline";  // engraving follows a stroke's centre line (its value here is the default shown)
  cli::add_svg_options(*sub, a.svg, "scale the drawing so its larger extent is this many mm (default: 1:1, as vepro import)",
                       "sampling step along the drawing");
  cli::after_parse(*sub, [] {
    cli::apply_one_tool_library("engrave", a.machine, a.given, a.input, a.plan.tool_diameter, a.plan.stock_top, a.plan.clearance,
                                a.plan.safe_z, a.job);
    if (a.plan.step_down > 0 && a.plan.depth / a.plan.step_down > kMaxLevels)
      cli::refuse("engrave", "--step-down", cli::default_text_of(a.plan.step_down),
                  "makes " + std::to_string(std::llround(std::ceil(a.plan.depth / a.plan.step_down))) + " levels of --depth " +
                      cli::default_text_of(a.plan.depth) + ", more than " + std::to_string(kMaxLevels));
    if (!std::isnan(a.plan.safe_z) && a.plan.safe_z < a.plan.stock_top + a.plan.clearance)
      cli::refuse("engrave", "--safe-z", cli::default_text_of(a.plan.safe_z),
                  "must lie at or above the clearance plane, --stock-top + --clearance = " + cli::default_text_of(a.plan.stock_top + a.plan.clearance) + " mm");
  });
  sub->callback([&rc] { rc = run_engrave(a); });
}};

}  // namespace
