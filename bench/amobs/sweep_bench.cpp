// AMOBS against Clipper 6 on public drawings with integer noise, r swept from 1 mm to the collapse radius:
// per radius both times (CPU, one thread, same run), their ratio and the loop counts; per input max/min over r.
// Run: amobs_sweep [corpus-dir] [--no-clipper | --clipper-all] [--only NAME] [--radius MM]
#include "amobs/amobs.h"
#include "amobs/keep_memory.h"
#include "tests/amobs/bitmap_outline.h"
#include "tests/amobs/drawing.h"
#include "tests/amobs/staircase.h"

#include <polyclipping/clipper.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <functional>
#include <string>
#include <vector>

namespace {

using vepro::amobs::Polyline;

double cpu_ms() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
}

// The least CPU time of a few calls (at least 3, or as many as fit in ~0.3 s), and its result.
template <class F>
double best_ms(F&& f, int min_runs = 3) {
  double best = INFINITY, spent = 0;
  for (int run = 0; run < min_runs || (spent < 300 && run < 50); ++run) {
    const double t0 = cpu_ms();
    f();
    const double dt = cpu_ms() - t0;
    best = std::min(best, dt), spent += dt;
  }
  return best;
}

std::size_t count_points(const std::vector<Polyline>& sets) {
  std::size_t n = 0;
  for (const auto& s : sets) n += s.points.size();
  return n;
}

struct Input {
  std::string name;
  std::vector<Polyline> sets;
  std::vector<double> radii;  // counts
};

constexpr std::size_t kClipperAll = 20'000;  // inputs up to this many points get Clipper at every radius

void sweep(Input in, bool clipper, bool clipper_all, double only_radius_mm) {
  if (std::isfinite(only_radius_mm)) in.radii = {only_radius_mm * 1000};
  ClipperLib::Paths paths;
  for (const auto& set : clipper ? in.sets : std::vector<Polyline>{}) {
    ClipperLib::Path path;
    for (const auto& p : set.points) path.push_back({std::llround(p.x), std::llround(p.y)});
    paths.push_back(std::move(path));
  }
  if (clipper) ClipperLib::SimplifyPolygons(paths, ClipperLib::pftEvenOdd);  // seconds on the dense inputs
  std::printf("\n%s: %zu points in %zu sets\n", in.name.c_str(), count_points(in.sets), in.sets.size());
  std::printf("%10s %10s %6s %10s %6s %8s\n", "r_mm", "amobs_ms", "loops", "clipper_ms", "loops", "ratio");
  double lo = INFINITY, hi = 0;
  bool collapsed = false;
  for (double r : in.radii) {
    if (collapsed && r < 0) continue;
    std::size_t loops = 0;
    const double t = best_ms([&] { loops = vepro::amobs::offset(in.sets, r).size(); });
    if (loops == 0 && r < 0) {
      collapsed = true;  // the pocket has no room left: the sweep ends there
      continue;
    }
    lo = std::min(lo, t), hi = std::max(hi, t);
    // Clipper grows about quadratically on dense noisy contours (minutes per offset at 100k points), so on
    // those it runs at the first radius only.
    const bool dense = !clipper_all && count_points(in.sets) > kClipperAll;
    if (!clipper || (dense && r != in.radii.front())) {
      std::printf("%10.2f %10.2f %6zu\n", r / 1000, t, loops);
      continue;
    }
    std::size_t clipper_loops = 0;
    const double tc = best_ms(
        [&] {
          ClipperLib::ClipperOffset offsetter(2.0, 0.25);
          offsetter.AddPaths(paths, ClipperLib::jtRound, ClipperLib::etClosedPolygon);
          ClipperLib::Paths solution;
          offsetter.Execute(solution, r);
          clipper_loops = solution.size();
        },
        1);
    std::printf("%10.2f %10.2f %6zu %10.2f %6zu %8.2f\n", r / 1000, t, loops, tc, clipper_loops, tc / t);
  }
  std::printf("%s: AMOBS max/min over the sweep %.2f (%.2f .. %.2f ms)\n", in.name.c_str(), hi / lo, lo, hi);
}

// Clipper's round offset of integer paths (after SimplifyPolygons even-odd, as the sweep), loops and CPU ms.
std::size_t clipper_loops(const ClipperLib::Paths& paths, double r) {
  ClipperLib::ClipperOffset offsetter(2.0, 0.25);
  offsetter.AddPaths(paths, ClipperLib::jtRound, ClipperLib::etClosedPolygon);
  ClipperLib::Paths solution;
  offsetter.Execute(solution, r);
  return solution.size();
}

// The differential fuzzer's inputs (tests/amobs/staircase.h): `count` generated staircases, each at its radius
// both ways; per size class the summed CPU times of both engines (least of 3 calls each, Clipper's simplification
// included, as a caller would need it) and the worst single case.
void staircases(int count) {
  struct Row {
    std::size_t cases = 0, points = 0, same_loops = 0;
    double amobs = 0, clipper = 0, worst = INFINITY;
  };
  const char* names[] = {"< 200 points", "200-999 points", ">= 1000 points"};
  Row rows[3];
  std::mt19937 rng(2027);
  for (int i = 0; i < count; ++i) {
    const int tenths = 10 + static_cast<int>(rng() % 291);
    const vepro::amobs::test::StaircaseCase c{static_cast<std::uint32_t>(rng()), static_cast<std::uint8_t>(rng()),
                                              static_cast<std::uint8_t>(rng()), static_cast<std::int16_t>(tenths),
                                              static_cast<std::uint8_t>(rng())};
    const std::vector<Polyline> sets = vepro::amobs::test::staircase(c);
    if (sets.empty()) continue;
    const std::size_t n = count_points(sets);
    Row& row = rows[n < 200 ? 0 : n < 1000 ? 1 : 2];
    for (double sign : {1.0, -1.0}) {
      const double r = sign * vepro::amobs::test::radius_of(c);
      std::size_t ours = 0, theirs = 0;
      const double t = best_ms([&] { ours = vepro::amobs::offset(sets, r).size(); });
      const double tc = best_ms([&] {
        ClipperLib::Paths paths;
        for (const auto& set : sets) {
          ClipperLib::Path path;
          for (const auto& p : set.points) path.push_back({std::llround(p.x), std::llround(p.y)});
          paths.push_back(std::move(path));
        }
        ClipperLib::SimplifyPolygons(paths, ClipperLib::pftEvenOdd);
        theirs = clipper_loops(paths, r);
      });
      ++row.cases, row.points += n, row.same_loops += ours == theirs;
      row.amobs += t, row.clipper += tc, row.worst = std::min(row.worst, tc / t);
    }
  }
  std::printf("\nstaircases (the fuzzer's generator), %d cases both ways\n", count);
  std::printf("%16s %6s %8s %10s %10s %8s %8s %6s\n", "class", "cases", "points", "amobs_ms", "clipper_ms", "ratio",
              "worst", "same");
  for (int k = 0; k < 3; ++k) {
    const Row& row = rows[k];
    if (row.cases == 0) continue;
    std::printf("%16s %6zu %8zu %10.2f %10.2f %8.2f %8.2f %6zu\n", names[k], row.cases, row.points / row.cases,
                row.amobs, row.clipper, row.clipper / row.amobs, row.worst, row.same_loops);
  }
}

std::vector<double> steps(double from_mm, double to_mm, int count, double sign) {
  std::vector<double> r;
  for (int i = 0; i < count; ++i)
    r.push_back(sign * 1000 * (from_mm * std::pow(to_mm / from_mm, count > 1 ? double(i) / (count - 1) : 0)));
  return r;
}

// The radii with one more, the target radius, in order of |r|.
std::vector<double> with(std::vector<double> radii, double extra_mm) {
  radii.push_back(extra_mm * 1000);
  std::stable_sort(radii.begin(), radii.end(), [](double a, double b) { return std::abs(a) < std::abs(b); });
  return radii;
}

}  // namespace

int main(int argc, char** argv) {
  vepro::amobs::keep_freed_memory();
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // a line per radius as it is measured (Clipper takes seconds)
  std::string corpus = VEPRO_CORPUS_DIR, only;
  bool clipper = true, clipper_all = false;
  double only_radius_mm = NAN;  // --radius: one radius instead of the sweep (for a profiler)  // --clipper-all: Clipper at every radius of the dense inputs too
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--no-clipper")) {
      clipper = false;
    } else if (!std::strcmp(argv[i], "--clipper-all")) {
      clipper_all = true;
    } else if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
      std::printf("usage: amobs_sweep [corpus-dir] [--no-clipper | --clipper-all] [--only NAME] [--radius MM]\n"
                  "  AMOBS and Clipper offset times (CPU, one thread) over a sweep of radii on each input.\n"
                  "  corpus-dir   the npm drawings (default %s, from scripts/fetch-corpus.sh)\n"
                  "  --no-clipper    AMOBS only\n"
                  "  --clipper-all   Clipper at every radius of the dense inputs too (minutes each)\n"
                  "  --only NAME     the inputs whose name contains NAME (\"staircases\": the fuzzer's generated cases)\n"
                  "  --radius MM     that radius only, instead of the sweep (signed, mm)\n",
                  VEPRO_CORPUS_DIR);
      return 0;
    } else if (!std::strcmp(argv[i], "--radius") && i + 1 < argc) {
      char* end = nullptr;
      only_radius_mm = std::strtod(argv[++i], &end);
      if (*end || !std::isfinite(only_radius_mm) || only_radius_mm == 0) {
        std::fprintf(stderr, "amobs_sweep: error: --radius %s: not a radius in mm\n", argv[i]);
        return 1;
      }
    } else if (!std::strcmp(argv[i], "--only") && i + 1 < argc) {
      only = argv[++i];
    } else {
      corpus = argv[i];
    }
  }
  const std::string mdi = corpus + "/mdi_svg/svg/";
  if (!std::fopen((mdi + "heart.svg").c_str(), "r")) {
    std::fprintf(stderr, "amobs_sweep: error: %s: drawing corpus missing (run scripts/fetch-corpus.sh)\n", mdi.c_str());
    return 1;
  }
  std::vector<std::function<Input()>> inputs{
      // The filled heart of issue 18: 100 mm, 100 µm step (3k points), pocket passes to its collapse.
      [&] { return Input{"heart 100 mm @100 um", vepro::amobs::test::imported(mdi + "heart.svg", 100, 100), with(steps(1, 40, 14, -1), -33)}; },
      // The cog at 2000 mm (98k points), pocket passes to r = -275 mm and on.
      [&] { return Input{"cog 2000 mm @100 um", vepro::amobs::test::imported(mdi + "cog.svg", 2000, 100), with(steps(1, 400, 14, -1), -275)}; },
      // Servo-sampled outlines: 64 chords per curve, 5 µm steps along them, whole counts.
      [&] {
        auto d = vepro::amobs::test::prepare_drawing(vepro::amobs::test::read_text(mdi + "phone-classic.svg"), 200'000,
                                                     64, 5);
        auto r = steps(1, 90, 12, -1);
        for (double p : steps(1, 90, 6, 1)) r.push_back(p);
        return Input{"phone-classic 200 mm, chords @5 um", d.samples, r};
      },
      [&] {
        auto d = vepro::amobs::test::prepare_drawing(vepro::amobs::test::read_text(mdi + "cat.svg"), 200'000, 64, 5);
        auto r = steps(1, 90, 12, -1);
        for (double p : steps(1, 90, 6, 1)) r.push_back(p);
        return Input{"cat 200 mm, chords @5 um", d.samples, r};
      },
      [&] {
        auto d = vepro::amobs::test::prepare_drawing(vepro::amobs::test::read_text(mdi + "flower.svg"), 200'000, 64, 5);
        auto r = steps(1, 90, 12, -1);
        for (double p : steps(1, 90, 6, 1)) r.push_back(p);
        return Input{"flower 200 mm, chords @5 um", d.samples, r};
      },
      [&] {
        auto d = vepro::amobs::test::prepare_drawing(vepro::amobs::test::read_text(VEPRO_RABBIT_SVG), 200'000, 64, 5);
        auto r = steps(1, 90, 12, -1);
        for (double p : steps(1, 90, 6, 1)) r.push_back(p);
        return Input{"rabbit 200 mm, chords @5 um", d.samples, r};
      },
      // A traced bitmap: noise pixels of 100 µm, 120 x 120 (staircases, diagonal touches).
      [&] {
        std::mt19937 rng(3);
        const auto bitmap = vepro::amobs::test::random_bitmap(rng, 0, 120);
        vepro::amobs::test::TraceOptions o;
        o.pixel = 100;
        o.keep_collinear = false;
        auto r = steps(0.03, 4, 8, -1);
        for (double p : steps(0.03, 4, 8, 1)) r.push_back(p);
        return Input{"bitmap blobs 120 px x 100 um", vepro::amobs::test::trace(bitmap, o, rng), r};
      },
      [&] {
        std::mt19937 rng(4);
        const auto bitmap = vepro::amobs::test::random_bitmap(rng, 4, 60);
        vepro::amobs::test::TraceOptions o;
        o.pixel = 100;
        auto r = steps(0.03, 1, 6, -1);
        for (double p : steps(0.03, 4, 6, 1)) r.push_back(p);
        return Input{"bitmap noise 60 px x 100 um", vepro::amobs::test::trace(bitmap, o, rng), r};
      },
  };
  if (clipper && (only.empty() || std::string("staircases").find(only) != std::string::npos) &&
      !std::isfinite(only_radius_mm))
    staircases(300);
  for (auto& make : inputs) {
    Input in = make();
    if (!only.empty() && in.name.find(only) == std::string::npos) continue;
    sweep(std::move(in), clipper, clipper_all, only_radius_mm);
  }
  return 0;
}
