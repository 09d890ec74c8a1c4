// The thesis' Fig. 3-5 / 3-13 / 3-14 experiment on the project's Club and Doodle curves: writes the SVG plots
// for docs/design/amobs.md and prints loops, e(j) statistics and run time per radius. Run: amobs_fig35 <output dir>
#include "amobs/amobs.h"
#include "amobs/shapes.h"
#include "amobs/svg.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace {

using namespace vepro::amobs;

double spacing(const Polyline& c) {
  double longest = 0;
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    const Point a = c.points[i], b = c.points[(i + 1) % c.points.size()];
    longest = std::max(longest, std::hypot(b.x - a.x, b.y - a.y));
  }
  return longest;
}

bool run_case(const char* name, const Polyline& base, const std::string& dir) {
  const std::vector<Polyline> sets{base};
  std::printf("%s: K = %zu, delta = %.1f counts\n", name, base.points.size(), spacing(base));
  std::printf("%8s %6s %8s %8s %8s %8s %9s\n", "r", "loops", "e_min", "e_max", "e_mean", "e_std", "time_ms");
  std::vector<OffsetFamily> families;
  for (double r : {-12500.0, -10000.0, -7500.0, -5000.0, -2500.0, 2500.0, 5000.0, 7500.0, 10000.0, 12500.0}) {
    const auto start = std::chrono::steady_clock::now();
    std::vector<Polyline> curves = offset(sets, r);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    const Accuracy a = accuracy(sets, curves, r);
    std::printf("%8.0f %6zu %8.3f %8.3f %8.3f %8.3f %9.2f\n", r, curves.size(), a.min, a.max, a.mean, a.stddev, ms);
    families.push_back({r, std::move(curves)});
  }
  std::ofstream svg(dir + "/" + name + ".svg");
  svg << svg_plot(sets, families);
  return static_cast<bool>(svg);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : ".";
  const bool ok = run_case("club", shapes::club(10000), dir) && run_case("doodle", shapes::doodle(20000), dir);
  if (!ok) std::fprintf(stderr, "amobs_fig35: error: %s: cannot write the SVG plots\n", dir.c_str());
  return ok ? 0 : 1;
}
