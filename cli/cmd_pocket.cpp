// `vepro pocket`: a user's SVG drawing to a safe, machine-ready pocketing job folder in one command (docs/cases.md).
#include "command.h"
#include "input_file.h"
#include "job_options.h"

#include "jobs/pocket_plan.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

namespace {

using namespace vepro;

struct PocketArgs {
  std::string input, output, stepover = "0.5", direction = "climb", entry = "ramp";
  std::string tool_diameter, sequence, tools = "0";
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

// A whole number or decimal, finite, the whole text (no trailing junk).
double number(const std::string& text, const std::string& what) {
  double v = 0;
  const char* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, v);
  if (text.empty() || r.ec != std::errc() || r.ptr != end || !std::isfinite(v))
    throw std::invalid_argument(what + ": '" + text + "' is not a number");
  return v;
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::size_t from = 0;
  for (std::size_t at; (at = text.find(separator, from)) != std::string::npos; from = at + 1) parts.push_back(text.substr(from, at - from));
  parts.push_back(text.substr(from));
  return parts;
}

// --tool-diameter 6 or 6,4,2 (each tool to --depth), or --sequence 6:2.5,4:2.5,2:3.5 (diameter:depth); --tool
// numbers one per distinct diameter, in the order they first appear.
void read_tools(PocketArgs& a) {
  if (a.sequence.empty() == a.tool_diameter.empty())
    throw std::invalid_argument(a.sequence.empty() ? "--tool-diameter D (or --sequence D:DEPTH,...) is required"
                                                   : "--tool-diameter and --sequence exclude each other (--sequence gives the diameters)");
  std::vector<jobs::SequenceEntry> entries;
  if (!a.sequence.empty()) {
    for (const std::string& entry : split(a.sequence, ',')) {
      const std::vector<std::string> parts = split(entry, ':');
      if (parts.size() != 2) throw std::invalid_argument("--sequence " + a.sequence + ": expected DIAMETER:DEPTH entries (6:2.5,4:2.5)");
      entries.push_back({number(parts[0], "--sequence diameter"), number(parts[1], "--sequence depth")});
    }
    if (a.plan.depth != 0) throw std::invalid_argument("--depth and --sequence exclude each other (each entry gives its depth)");
  } else {
    if (a.plan.depth == 0) throw std::invalid_argument("--depth is required");
    for (const std::string& d : split(a.tool_diameter, ',')) entries.push_back({number(d, "--tool-diameter"), a.plan.depth});
  }
  for (const jobs::SequenceEntry& e : entries)
    if (!(e.diameter > 0) || !(e.depth > 0))
      throw std::invalid_argument(std::string(a.sequence.empty() ? "--tool-diameter and --depth" : "--sequence " + a.sequence) +
                                  ": diameters and depths must be positive mm");
  a.plan.tool_diameter = entries.front().diameter;
  a.plan.depth = 0;
  for (const jobs::SequenceEntry& e : entries) a.plan.depth = std::max(a.plan.depth, e.depth);
  if (entries.size() > 1) a.plan.sequence = entries;
  std::vector<double> distinct;
  for (const jobs::SequenceEntry& e : entries)
    if (std::find(distinct.begin(), distinct.end(), e.diameter) == distinct.end()) distinct.push_back(e.diameter);
  std::vector<std::uint32_t> numbers;
  for (const std::string& n : split(a.tools, ',')) {
    const double v = number(n, "--tool");
    if (!(v >= 0 && v <= 63 && v == std::floor(v))) throw std::invalid_argument("--tool " + n + ": a tool number is a whole number 0..63");
    numbers.push_back(static_cast<std::uint32_t>(v));
  }
  if (distinct.size() == 1) {
    if (numbers.size() != 1) throw std::invalid_argument("--tool " + a.tools + ": one tool, one number");
    a.job.tool = numbers.front();
  } else if (a.tools != "0") {
    if (numbers.size() != distinct.size())
      throw std::invalid_argument("--tool " + a.tools + ": " + std::to_string(distinct.size()) + " tools need as many numbers");
    a.job.tool_numbers = numbers;
  }
}

int run_pocket(PocketArgs& a) {
  using namespace vepro::cli;
  std::ifstream in;
  if (!open_input(in, "pocket", a.input)) return kExitInputError;
  std::ostringstream text;
  text << in.rdbuf();
  std::vector<cases::BaseSet> sets;
  try {
    read_tools(a);
    a.plan.stepover = stepover_mm(a.stepover, a.plan.tool_diameter);
    // A fraction of the diameter applies to each tool of a sequence.
    if (!a.plan.sequence.empty() && a.stepover.find("mm") == std::string::npos) a.plan.stepover_fraction = number(a.stepover, "--stepover");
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
  sub->add_option("--tool-diameter", a.tool_diameter,
                  "end mill diameter, mm; several (6,4,2): each smaller tool cuts only what the larger ones left");
  sub->add_option("--sequence", a.sequence,
                  "tool sequence DIAMETER:DEPTH,... (6:2.5,4:2.5,2:3.5): each entry cuts to its depth what the earlier ones left");
  sub->add_option("--depth", a.plan.depth, "pocket depth below the stock top, mm (with --tool-diameter)");
  sub->add_option("--step-down", a.plan.step_down, "depth per level, mm (default: the whole depth)");
  sub->add_option("--stepover", a.stepover, "distance between passes: a fraction of the tool diameter or a distance like 2.5mm")->capture_default_str();
  sub->add_option("--stock-top", a.plan.stock_top, "Z of the stock top, mm")->capture_default_str();
  sub->add_option("--clearance", a.plan.clearance, "height above the stock top where rapids end, mm")->capture_default_str();
  sub->add_option("--safe-z", a.plan.safe_z, "absolute Z of rapid travel, start and end, mm (default: stock top + 5)");
  sub->add_option("--allowance", a.plan.allowance, "stock left on the walls, mm")->capture_default_str();
  sub->add_flag("--finish-pass", a.plan.finish_pass, "one last wall pass at full depth, at the tool radius");
  sub->add_option("--direction", a.direction, "climb or conventional (spindle clockwise, M3)")->capture_default_str();
  sub->add_option("--entry", a.entry, "ramp (down along the level's first pass, in laps on short loops) or plunge (straight, centre-cutting tools)")->capture_default_str();
  sub->add_option("--ramp-angle", a.plan.ramp_degrees, "slope of ramped entries, degrees")->capture_default_str();
  cli::add_machine_options(*sub, a.job, "cutting feed, mm/min (G-code F)", "feed of descents (plunges and ramps), mm/min", nullptr);
  sub->add_option("--tool", a.tools, "tool number (T n M6), 0..63, one per distinct diameter (1,2,3); 0: no tool change")
      ->capture_default_str();
  cli::add_svg_options(*sub, a.svg, "scale the drawing so its larger extent is this many mm (default: 1:1, as vepro import)",
                       "sampling step along the drawing, micrometres");
  sub->callback([&rc] { rc = run_pocket(a); });
}};

}  // namespace
