// Finishing jobs: the tool-tip base curve of a profile, the pass table, the layout of finishing.vasm, the job folder.
#include "finish_job.h"
#include "job_budget.h"

#include "vm/vector_unit.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace vepro::jobs {
namespace {

periph::Curve xz_curve(const std::vector<CountPoint>& points) {
  std::vector<std::int32_t> xs, zs;
  for (const CountPoint& p : points) xs.push_back(p.x), zs.push_back(p.y);
  periph::Curve c;
  c.set_axis(1, std::move(xs));
  c.set_axis(3, std::move(zs));
  return c;
}

double mean_z(const periph::Curve& c) {
  double sum = 0;
  for (std::size_t i = 0; i < c.length(); ++i) sum += c.at(3, i);
  return c.length() ? sum / static_cast<double>(c.length()) : 0;
}

// Profile height at x (linear between points; clamped at the ends).
double height(const std::vector<CountPoint>& p, double x) {
  if (x <= p.front().x) return p.front().y;
  if (x >= p.back().x) return p.back().y;
  auto it = std::upper_bound(p.begin(), p.end(), x, [](double v, const CountPoint& q) { return v < q.x; });
  const CountPoint& b = *it;
  const CountPoint& a = *(it - 1);
  return b.x == a.x ? std::max(a.y, b.y) : a.y + (x - a.x) * (b.y - a.y) / (b.x - a.x);
}

// A flat end mill's tip over the profile: the highest profile point under its bottom face [x - R, x + R],
// sampled at the profile's points and where the face's edges pass them (the breakpoints of that maximum).
std::vector<CountPoint> flat_tip(const std::vector<CountPoint>& p, double radius) {
  std::vector<double> xs;
  for (const CountPoint& q : p) xs.push_back(q.x), xs.push_back(q.x - radius), xs.push_back(q.x + radius);
  std::sort(xs.begin(), xs.end());
  std::vector<CountPoint> tip;
  for (double x : xs) {
    if (x < p.front().x || x > p.back().x) continue;
    double top = std::max(height(p, x - radius), height(p, x + radius));
    for (const CountPoint& q : p)
      if (q.x >= x - radius && q.x <= x + radius) top = std::max<double>(top, q.y);
    const CountPoint c{static_cast<std::int32_t>(std::lround(x)), static_cast<std::int32_t>(std::ceil(top))};
    if (tip.empty() || !(tip.back() == c)) tip.push_back(c);
  }
  return tip;
}

}  // namespace

JobResult write_finish_job(std::vector<CountPoint> profile, const FinishOptions& o, const JobSettings& settings,
                           std::ostream& log) {
  auto bad = [](const std::string& what) { throw std::invalid_argument(what); };
  auto bad_option = [](const std::string& what) { throw JobOptionError(what); };
  for (auto [v, name] : {std::pair{o.tool_diameter, "--tool-diameter"}, std::pair{o.length, "--length"}, std::pair{o.stepover, "--stepover"}})
    if (!(v > 0 && std::isfinite(v))) bad_option(std::string(name) + " must be a positive number of mm");
  if (!(o.clearance > 0)) bad_option("--clearance must be a positive number of mm");
  if (profile.size() < 2) bad("the profile needs at least two points");
  if (profile.front().x > profile.back().x) std::reverse(profile.begin(), profile.end());
  for (std::size_t i = 1; i < profile.size(); ++i)
    if (profile[i].x < profile[i - 1].x)
      bad("the profile goes back in x at point " + std::to_string(i + 1) + ": a finishing profile is a curve z(x)");
  const double cpm = o.counts_per_mm, radius = o.tool_diameter / 2 * cpm;

  // The base curve the program offsets, and the offset radius of every pass.
  std::vector<CountPoint> base;
  std::int32_t r = 0;
  if (o.shape == ToolShape::kBall) {
    for (const CountPoint& q : profile) base.push_back({q.x, static_cast<std::int32_t>(std::lround(q.y - radius))});
    // GCO's positive side of an open curve is the right of its travel: the air above a profile run in +x lies
    // on its left. Taken from the engine itself rather than assumed.
    const auto rr = static_cast<std::int32_t>(std::lround(radius));
    const periph::Curve c = xz_curve(base);
    r = mean_z(vm::offset_curves(c, rr)) > mean_z(c) ? rr : -rr;
  } else {
    base = flat_tip(profile, radius);
  }

  std::int32_t highest = profile.front().y;
  for (const CountPoint& q : profile) highest = std::max(highest, q.y);
  const double top_mm = std::isnan(o.stock_top) ? highest / cpm : o.stock_top;
  // Below the profile, the passes would cut above the stock top and the clearance plane: the stream's check
  // refuses that, and the fault is the options', not the program's.
  if (top_mm * cpm < highest) {
    std::ostringstream why;
    why << "--stock-top " << top_mm << " lies below the profile's highest point, Z " << highest / cpm
        << " mm: the passes would run above the stock (give a stock top at or above it; default: that point)";
    throw JobOptionError(why.str());
  }
  const double safe_mm = std::isnan(o.safe_z) ? top_mm + 5 : o.safe_z;
  if (safe_mm < top_mm + o.clearance) bad_option("--safe-z must lie at or above the clearance plane (stock top + clearance)");
  // Counted in double first: a tiny stepover makes more passes than any integer holds, and no memory would.
  const double pass_count = std::ceil(o.length / o.stepover - 1e-9) + 1;
  std::ostringstream sweep;
  sweep << "--stepover " << o.stepover << " over --length " << o.length << ": " << pass_count << " passes";
  check_budget(finish_setpoints(base, pass_count, o.length * cpm / (pass_count - 1)), settings.max_memory, sweep.str());
  if (!(pass_count <= double(1u << 28)))  // the pass table lies in the 32-bit memory map, 4 bytes a pass
    throw JobOptionError(sweep.str() + ": more than the 2^28 passes a job's memory map holds");
  const auto passes = static_cast<std::size_t>(pass_count);
  const auto dy = static_cast<std::int32_t>(std::lround(o.length * cpm / static_cast<double>(passes - 1)));

  BaseSet set;
  set.points = base;
  const Files files = write_base("z", {set}, settings.dir);
  std::ostringstream layout;
  const std::size_t n = base.size();
  const std::uint32_t rtab = 64, bcurx = rtab + static_cast<std::uint32_t>(4 * passes);
  const std::uint32_t bcurz = bcurx + static_cast<std::uint32_t>(files.image_bytes[0]);
  const std::uint32_t code = bcurz + static_cast<std::uint32_t>(files.image_bytes[1]);
  const auto c = [&](double mm) { return std::lround(mm * cpm); };
  layout << "; Memory layout of a finishing job, written by `vepro finish` (docs/reference/jobs.md, \"vepro finish\").\n"
         << "CurvePoints     EQU " << n << "\nBaseCurvePoints EQU " << n << "\nX0              EQU 0x0\nY0              EQU 0x4\n"
         << "Z0              EQU 0x8\nDeltaY          EQU 0xC\nZLink           EQU 0x10\nNPass           EQU 0x14\n"
         << "ZClear          EQU 0x18\nLinkMax         EQU 0x1C\nSpindle         EQU 0x20\nRtab            EQU " << rtab
         << "\nRtabLast        EQU " << 4 * passes - 1 << "\nBcurX           EQU " << bcurx << "\nBcurZ           EQU " << bcurz
         << "\nCodeOrigin      EQU " << code << "\n"
         << "        DATA     X0, " << base.front().x << ", 0, " << c(safe_mm) << ", " << dy << ", " << c(safe_mm) << ", " << passes
         << ", " << c(top_mm + o.clearance) << ", " << dy + 1 << ", " << spindle_word(settings) << "\n"
         << "; the offset radius of every pass (counts): the tool radius for a ball tool, 0 for a flat one\n";
  for (std::size_t i = 0; i < passes; i += 16) {
    layout << "        DATA     " << rtab + 4 * i;
    for (std::size_t k = i; k < std::min(passes, i + 16); ++k) layout << ", " << r;
    layout << '\n';
  }
  layout << "        DY10FILE BcurX, \"bcur-x.dy10\"\n        DY10FILE BcurZ, \"bcur-z.dy10\"\n";

  JobFolder folder;
  folder.program = kFinishingProgram;
  folder.layout = layout.str();
  folder.check.stock_top = top_mm;
  folder.check.clearance = o.clearance;
  folder.check.safe_z = safe_mm;
  folder.check.counts_per_mm = cpm;
  // A pass starts with a straight descent to the profile at its end: ball and flat finishing tools cut at the centre.
  folder.check.allow_plunge = true;
  std::ostringstream head;
  head << "job " << settings.name << ": finish, " << passes << " zig-zag passes " << dy / cpm << " mm apart over "
       << o.length << " mm, " << (o.shape == ToolShape::kBall ? "ball" : "flat") << " tool " << o.tool_diameter << " mm\n";
  folder.summary = head.str();
  folder.base_points = files.base_points;
  folder.compressed_bytes = files.image_bytes[0] + files.image_bytes[1];
  auto& curve = folder.base_curves.emplace_back();  // the profile the passes follow, in its XZ plane at Y 0
  for (const CountPoint& q : base) curve.push_back({double(q.x), 0, double(q.y)});
  // Each pass descends straight onto the profile from the clearance plane.
  folder.description.kind = "finish";
  folder.description.tools = {{settings.tool, o.tool_diameter, o.shape == ToolShape::kBall ? "ball" : "flat", {}}};
  folder.description.entry = "plunge";
  folder.description.plunge_entries_allowed = true;
  return run_job_folder(folder, settings, log);
}

}  // namespace vepro::jobs
