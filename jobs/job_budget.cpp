// Estimates of a job's stream and its memory budget (job_budget.h).
#include "job_budget.h"

#include "peripherals/fault.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace vepro::jobs {
namespace {

constexpr double kSilCounts = 50;  // SIL of examples/pocketing and examples/finishing: one setpoint per 50 counts at most

double length(const std::vector<CountPoint>& points, bool closed) {
  double sum = 0;
  for (std::size_t i = 1; i < points.size(); ++i) sum += std::hypot(double(points[i].x) - points[i - 1].x, double(points[i].y) - points[i - 1].y);
  if (closed && points.size() > 2) sum += std::hypot(double(points.front().x) - points.back().x, double(points.front().y) - points.back().y);
  return sum;
}

std::string in_units(double bytes) {
  const bool giga = bytes >= double(std::uint64_t{1} << 30);
  char text[32];
  std::snprintf(text, sizeof text, "%.1f %s", bytes / double(std::uint64_t{1} << (giga ? 30 : 20)), giga ? "GiB" : "MiB");
  return text;
}

}  // namespace

std::uint64_t setpoint_budget(std::uint64_t max_memory) {
  return max_memory == 0 ? 0 : std::max<std::uint64_t>(1, static_cast<std::uint64_t>(double(max_memory) / kJobBytesPerSetpoint));
}

void check_budget(double setpoints, std::uint64_t max_memory, const std::string& what) {
  const double bytes = setpoints * kJobBytesPerSetpoint;
  if (max_memory == 0 || bytes <= double(max_memory)) return;
  char count[32];
  std::snprintf(count, sizeof count, "%.3g", setpoints);
  throw JobOptionError(what + ": about " + count + " setpoints, about " + in_units(bytes) + ", more than --max-memory " +
                    std::to_string(max_memory) + " (" + in_units(double(max_memory)) + ") allows");
}

double pocket_setpoints(const std::vector<BaseSet>& sets, const PocketOptions& o) {
  const double cpm = o.counts_per_mm;
  const double levels = o.step_down > 0 ? std::ceil(o.depth / o.step_down - 1e-9) : 1;
  double swept = 0, walls = 0;
  for (const BaseSet& s : sets) {
    if (s.closed) swept += std::fabs(twice_signed_area(s)) / 2;
    walls += std::max(double(s.points.size()), length(s.points, s.closed) / kSilCounts);
  }
  const double stepover = o.stepover * cpm;
  return std::max(1.0, levels) * (swept / std::max(stepover, 1e-9) / kSilCounts + walls);
}

double finish_setpoints(const std::vector<CountPoint>& base, double passes, double pass_spacing_counts) {
  const double per_pass = std::max(double(base.size()), length(base, false) / kSilCounts) + pass_spacing_counts / kSilCounts + 1;
  return passes * per_pass;
}

void BudgetSink::write(const periph::SetpointBlock& block) {
  if (over_) return;
  if (max_setpoints_ && memory.stream.size() + block.size() > max_setpoints_) {
    over_ = true;
    periph::fault(periph::FaultKind::kStepLimit, "the stream passes " + std::to_string(max_setpoints_) + " setpoints (--max-memory)");
  }
  memory.write(block);
  if (progress) progress->set(memory.stream.size());
}

}  // namespace vepro::jobs
