// Pocketing plans for the Rabbit and Flower cases: which negative offsets, at which depths, with which tools.
#include "pocketing.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace vepro::cases {
namespace {

constexpr double kWorkpieceX = 300, kWorkpieceY = 200, kWorkpieceZ = 20;  // Table 5-7, mm
constexpr double kSafeAboveTopMm = 5;                                     // Zup of Table 5-9
constexpr std::int64_t kSeparator = INT32_MIN;  // the VM's base-set separator word (periph::kPieceSeparator)

// Even-odd rule over every set: inside the outer boundary and outside all islands.
bool in_pocket(const std::vector<drawing::BaseSet>& sets, double x, double y) {
  bool inside = false;
  for (const drawing::BaseSet& set : sets) {
    const auto& p = set.points;
    for (std::size_t i = 0, j = p.size() - 1; i < p.size(); j = i++) {
      if ((p[i].y > y) != (p[j].y > y) &&
          x < p[j].x + (y - p[j].y) * static_cast<double>(p[i].x - p[j].x) / (p[i].y - p[j].y))
        inside = !inside;
    }
  }
  return inside;
}

}  // namespace

double twice_signed_area(const drawing::BaseSet& set) {
  double area = 0;
  const auto& p = set.points;
  for (std::size_t i = 0, j = p.size() - 1; i < p.size(); j = i++)
    area += static_cast<double>(p[j].x) * p[i].y - static_cast<double>(p[i].x) * p[j].y;
  return area;
}

void orient_for_pocketing(std::vector<drawing::BaseSet>& sets) {
  if (sets.empty()) return;
  for (const drawing::BaseSet& set : sets)
    if (!set.closed || set.points.size() < 3) throw std::invalid_argument("pocketing needs closed base sets");
  const auto outer = std::max_element(sets.begin(), sets.end(), [](const drawing::BaseSet& a, const drawing::BaseSet& b) {
    return std::fabs(twice_signed_area(a)) < std::fabs(twice_signed_area(b));
  });
  std::rotate(sets.begin(), outer, outer + 1);
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const bool counter_clockwise = twice_signed_area(sets[i]) > 0;
    if (counter_clockwise != (i == 0)) std::reverse(sets[i].points.begin(), sets[i].points.end());
  }
}

double clearing_radius(const std::vector<drawing::BaseSet>& sets, int grid) {
  if (sets.empty()) return 0;
  std::int32_t min_x = std::numeric_limits<std::int32_t>::max(), min_y = min_x, max_x = 0, max_y = 0;
  for (const drawing::CountPoint& p : sets[0].points)
    min_x = std::min(min_x, p.x), max_x = std::max(max_x, p.x), min_y = std::min(min_y, p.y), max_y = std::max(max_y, p.y);
  // Distances to a thinned copy of the curves, consecutive points about half a grid spacing apart.
  const double spacing = std::max(max_x - min_x, max_y - min_y) / static_cast<double>(grid);
  std::vector<drawing::BaseSet> thin;
  for (const drawing::BaseSet& set : sets) {
    drawing::BaseSet& t = thin.emplace_back(drawing::BaseSet{{set.points.front()}, true});
    for (const drawing::CountPoint& p : set.points)
      if (std::hypot(p.x - t.points.back().x, p.y - t.points.back().y) >= spacing / 2) t.points.push_back(p);
  }
  double best = 0;
  for (int i = 0; i <= grid; ++i) {
    for (int j = 0; j <= grid; ++j) {
      const double x = min_x + spacing * i, y = min_y + spacing * j;
      if (x > max_x || y > max_y || !in_pocket(thin, x, y)) continue;
      double nearest = std::numeric_limits<double>::infinity();
      for (const drawing::BaseSet& t : thin)
        for (const drawing::CountPoint& p : t.points) nearest = std::min(nearest, std::hypot(p.x - x, p.y - y));
      best = std::max(best, nearest);
    }
  }
  return best;
}

PocketPlan plan_pocketing(const std::vector<PocketSequence>& sequences, double clearing, double top_z_mm) {
  PocketPlan plan;
  for (std::size_t s = 0; s < sequences.size(); ++s) {
    const double tool_radius = to_counts(sequences[s].tool_diameter_mm / 2);
    const bool same_depth_as_before = s > 0 && sequences[s - 1].depth_mm == sequences[s].depth_mm;
    const double previous_radius = same_depth_as_before ? to_counts(sequences[s - 1].tool_diameter_mm / 2) : 0;
    double distance = tool_radius;
    plan.offsets.push_back(static_cast<std::int32_t>(-distance));
    const auto more = [&] {
      return same_depth_as_before ? distance + tool_radius < previous_radius : distance + tool_radius < clearing;
    };
    while (more()) {
      distance += tool_radius;
      plan.offsets.push_back(static_cast<std::int32_t>(-distance));
    }
    plan.levels.push_back({to_counts(top_z_mm - sequences[s].depth_mm), plan.offsets.size(),
                           sequences[s].tool_diameter_mm});
  }
  return plan;
}

CaseData make_pocketing_case(const std::string& name, std::vector<drawing::BaseSet> sets,
                             const std::vector<PocketSequence>& sequences) {
  orient_for_pocketing(sets);
  std::int32_t max_x = 0, max_y = 0;
  for (const drawing::BaseSet& set : sets)
    for (const drawing::CountPoint& p : set.points) max_x = std::max(max_x, p.x), max_y = std::max(max_y, p.y);
  const std::int32_t shift_x = (to_counts(kWorkpieceX) - max_x) / 2, shift_y = (to_counts(kWorkpieceY) - max_y) / 2;
  if (shift_x < 0 || shift_y < 0) throw std::invalid_argument(name + ": the drawing is larger than the workpiece");

  // Both files repeat each (closed) set's first point at its end, as `vepro import` writes them; bcur.csv is
  // the curve-register layout the VM loads (peripherals/curve.h): a row of separator words between sets.
  CaseTable base{"base", {"set", "x", "y"}, {}};
  CaseTable bcur{"bcur", {"x", "y"}, {}};
  for (std::size_t i = 0; i < sets.size(); ++i) {
    if (i > 0) bcur.rows.push_back({kSeparator, kSeparator});
    for (drawing::CountPoint& p : sets[i].points) p = {p.x + shift_x, p.y + shift_y};
    auto add_row = [&](const drawing::CountPoint& p) {
      base.rows.push_back({static_cast<std::int64_t>(i), p.x, p.y});
      bcur.rows.push_back({p.x, p.y});
    };
    for (const drawing::CountPoint& p : sets[i].points) add_row(p);
    add_row(sets[i].points.front());
  }
  const PocketPlan plan = plan_pocketing(sequences, clearing_radius(sets), kWorkpieceZ);
  CaseTable offsets{"offsets", {"index", "r"}, {}};
  for (std::size_t i = 0; i < plan.offsets.size(); ++i) offsets.rows.push_back({static_cast<std::int64_t>(i), plan.offsets[i]});
  CaseTable levels{"levels", {"level", "z", "end", "tool_diameter_um"}, {}};
  for (std::size_t i = 0; i < plan.levels.size(); ++i)
    levels.rows.push_back({static_cast<std::int64_t>(i), plan.levels[i].z, static_cast<std::int64_t>(plan.levels[i].end),
                           to_counts(plan.levels[i].tool_diameter_mm)});
  const std::int32_t safe_z = to_counts(kWorkpieceZ + kSafeAboveTopMm);
  CaseTable initial{"initial", {"x0", "y0", "z0", "zup"}, {{0, 0, safe_z, safe_z}}};
  return {name, {base, bcur, offsets, levels, initial}};
}

std::vector<PocketSequence> rabbit_sequences() { return {{6, 2.5}, {4, 2.5}, {2, 2.5}, {2, 3.5}}; }
std::vector<PocketSequence> flower_sequences() { return {{6, 2}, {4, 2}, {2, 1}, {2, 2.5}, {4, 3.5}, {2, 3.5}}; }

}  // namespace vepro::cases
