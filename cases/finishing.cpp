// Finishing-case generators: semicircle-based Sphere and Bottle, and a Handset from an analytic surface.
#include "finishing.h"

#include "drawing/polyline.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

namespace vepro::cases {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kClearanceMm = 5;  // safe height above the part for the initial position
constexpr double kLinkZMm = 5;      // rapid moves between passes rise to this Z: the thesis' `MOV Zup,5` (Table 5-3)
constexpr std::size_t kPasses = 100;

using Row = std::vector<std::int64_t>;

// The base semicircle runs from +X over the top to -X (counter-clockwise in XZ), so its centre is on the left
// of the direction of travel and a negative offset radius shrinks it (docs/design/cases.md, offset sign).
CaseTable semicircle_base(double radius_mm) {
  CaseTable base{"base", {"set", "x", "z"}, {}};
  for (std::size_t i = 0; i < kFinishingCurvePoints; ++i) {
    const double angle = kPi * static_cast<double>(i) / (kFinishingCurvePoints - 1);
    base.rows.push_back({0, to_counts(radius_mm + radius_mm * std::cos(angle)), to_counts(radius_mm * std::sin(angle))});
  }
  return base;
}

// 100 passes 1 mm apart along Y, centred in each 1 mm band: y = 0.5, 1.5, ..., 99.5 mm.
double pass_y_mm(std::size_t pass) { return 0.5 + static_cast<double>(pass); }

CaseData semicircle_case(const char* name, double radius_mm, const std::function<double(double)>& section_radius) {
  CaseTable offsets{"offsets", {"pass", "r"}, {}};
  for (std::size_t i = 0; i < kPasses; ++i)
    offsets.rows.push_back({static_cast<std::int64_t>(i), to_counts(section_radius(pass_y_mm(i)) - radius_mm)});
  CaseTable initial{"initial", {"x0", "y0", "z0", "dy", "zup"},
                    {{0, to_counts(pass_y_mm(0)), to_counts(radius_mm + kClearanceMm), to_counts(1), to_counts(kLinkZMm)}}};
  return {name, {semicircle_base(radius_mm), offsets, initial}};
}

// Bottle profile along its axis, mm: rounded bottom, body, shoulder, neck, cap (all radii <= 20 mm).
double bottle_radius(double y) {
  if (y < 4) return 16 + 4 * std::sqrt(1 - std::pow((4 - y) / 4, 2));
  if (y < 70) return 20;
  if (y < 85) return 9 + 11 * (1 + std::cos(kPi * (y - 70) / 15)) / 2;
  if (y < 91) return 9;
  if (y < 97) return 11;
  return 8 + 3 * std::sqrt(std::max(0.0, 1 - std::pow((y - 97) / 3, 2)));
}

// Handset surface: an earpiece and a mouthpiece bulb joined by a narrower handle, rounded ends.
struct HandsetSection {
  double centre, half_width, height;  // mm, before normalisation
};
HandsetSection handset_section(double y) {
  const double bulbs = std::exp(-std::pow((y - 38) / 30, 4)) + std::exp(-std::pow((y - 202) / 30, 4));
  const double ends = std::sqrt(1 - std::pow((y - 120) / 120, 8));
  return {2 * std::sin(kPi * y / 240), (22 + 21 * bulbs) * ends, (24 + 12 * bulbs) * std::sqrt(ends)};
}

// Superellipse section (exponent 3: flat top, steep sides), tilted slightly so no two sections are alike.
drawing::Polyline handset_curve(const HandsetSection& s, double y) {
  constexpr std::size_t kDense = 20000;
  drawing::Polyline dense;
  for (std::size_t i = 0; i <= kDense; ++i) {
    const double t = kPi * static_cast<double>(i) / kDense;
    const double c = std::cos(t), sn = std::sin(t);
    const double u = std::copysign(std::pow(std::fabs(c), 2.0 / 3), c);
    const double tilt = 1 + 0.06 * u * std::sin(2 * kPi * y / 240);
    dense.push_back({s.centre + s.half_width * u, s.height * std::pow(sn, 2.0 / 3) * tilt});
  }
  return drawing::resample(dense, kFinishingCurvePoints, false);
}

}  // namespace

CaseData make_sphere() {
  constexpr double kRadius = 50;
  return semicircle_case("sphere", kRadius, [](double y) { return std::sqrt(kRadius * kRadius - std::pow(y - kRadius, 2)); });
}

CaseData make_bottle() { return semicircle_case("bottle", 20, bottle_radius); }

CaseData make_handset() {
  constexpr std::size_t kCurves = 50;
  constexpr double kLength = 240, kWidth = 86, kHeight = 36;
  const double spacing = kLength / kCurves;
  std::vector<drawing::Polyline> curves;
  double min_x = 1e9, max_x = -1e9, max_z = 0;
  for (std::size_t i = 0; i < kCurves; ++i) {
    const double y = spacing * (0.5 + static_cast<double>(i));
    curves.push_back(handset_curve(handset_section(y), y));
    for (drawing::Vec2 p : curves.back()) min_x = std::min(min_x, p.x), max_x = std::max(max_x, p.x), max_z = std::max(max_z, p.y);
  }
  // Normalised so the surface spans exactly 86 x 36 mm, with x starting at 0.
  const double sx = kWidth / (max_x - min_x), sz = kHeight / max_z;
  CaseTable base{"base", {"set", "x", "z"}, {}};
  CaseTable mean_x{"mx", {"set", "mx"}, {}};
  CaseTable offsets{"offsets", {"pass", "r"}, {}};
  for (std::size_t i = 0; i < kCurves; ++i) {
    std::int64_t sum = 0;
    for (drawing::Vec2 p : curves[i]) {
      const Row row{static_cast<std::int64_t>(i), to_counts((p.x - min_x) * sx), to_counts(p.y * sz)};
      sum += row[1];
      base.rows.push_back(row);
    }
    mean_x.rows.push_back({static_cast<std::int64_t>(i), sum / static_cast<std::int64_t>(curves[i].size())});
    offsets.rows.push_back({static_cast<std::int64_t>(i), 0});
  }
  CaseTable initial{"initial", {"x0", "y0", "z0", "dy", "zup"},
                    {{0, to_counts(spacing / 2), to_counts(kHeight + kClearanceMm), to_counts(spacing), to_counts(kLinkZMm)}}};
  return {"handset", {base, offsets, initial, mean_x}};
}

}  // namespace vepro::cases
