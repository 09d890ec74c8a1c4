// AMOBS offset time and peak heap vs base points K (Club-like contour, r = 5 mm), the Rabbit pocket (thesis Table
// 5-10 scale) at large radii, and Clipper 6's round offset of the same contours. Run: amobs_bench [--benchmark_filter=...]
#include "amobs/amobs.h"
#include "amobs/keep_memory.h"
#include "amobs/shapes.h"
#include "drawing/svg_import.h"

#include <benchmark/benchmark.h>
#include <polyclipping/clipper.hpp>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <map>
#include <new>
#include <vector>

// Heap accounting: every allocation of this process goes through here, so a benchmark can report the peak
// number of bytes live during one offset call.
namespace {
std::atomic<long long> live_bytes{0}, peak_bytes{0};
void note(long long delta) {
  const long long now = live_bytes += delta;
  long long peak = peak_bytes.load();
  while (now > peak && !peak_bytes.compare_exchange_weak(peak, now)) {
  }
}
}  // namespace

void* operator new(std::size_t size) {
  void* p = std::malloc(size + 16);
  if (!p) throw std::bad_alloc();
  *static_cast<std::size_t*>(p) = size;
  note(static_cast<long long>(size));
  return static_cast<char*>(p) + 16;
}
void operator delete(void* p) noexcept {
  if (!p) return;
  char* block = static_cast<char*>(p) - 16;
  note(-static_cast<long long>(*reinterpret_cast<std::size_t*>(block)));
  std::free(block);
}
void operator delete(void* p, std::size_t) noexcept { operator delete(p); }

namespace {

using vepro::amobs::Polyline;

constexpr double kRadius = 5000;  // counts (µm)

const std::vector<Polyline>& contour(std::size_t points) {
  static std::map<std::size_t, std::vector<Polyline>> cache;
  auto [it, fresh] = cache.try_emplace(points);
  if (fresh) it->second.push_back(vepro::amobs::shapes::club(points));
  return it->second;
}

// The Rabbit drawing as `vepro_gen_cases` imports it: 244.1 mm, sampled every 7.47 µm and rounded to whole
// counts (220k points in 11 sets: the outline and its islands).
const std::vector<Polyline>& rabbit() {
  static const std::vector<Polyline> sets = [] {
    std::ifstream in(VEPRO_RABBIT_SVG);
    std::stringstream text;
    text << in.rdbuf();
    std::vector<Polyline> out;
    for (const auto& set : vepro::drawing::import_svg(text.str(), {244.1, 1000, 7.47})) {
      Polyline p{{}, set.closed};
      for (const auto& q : set.points) p.points.push_back({double(q.x), double(q.y)});
      out.push_back(std::move(p));
    }
    return out;
  }();
  return sets;
}

std::size_t point_count(const std::vector<Polyline>& sets) {
  std::size_t n = 0;
  for (const auto& s : sets) n += s.points.size();
  return n;
}

void run_offsets(benchmark::State& state, const std::vector<Polyline>& base, double radius) {
  std::size_t loops = 0, points = 0;
  long long peak = 0;
  for (auto _ : state) {
    peak_bytes = live_bytes.load();
    const long long before = live_bytes.load();
    const auto curves = vepro::amobs::offset(base, radius);
    peak = std::max(peak, peak_bytes.load() - before);
    loops = curves.size();
    points = 0;
    for (const auto& c : curves) points += c.points.size();
    benchmark::DoNotOptimize(curves.data());
  }
  state.counters["loops"] = static_cast<double>(loops);
  state.counters["out_points"] = static_cast<double>(points);
  state.counters["peak_MB"] = static_cast<double>(peak) / 1e6;
  state.counters["ns_per_point"] =
      benchmark::Counter(static_cast<double>(point_count(base)), benchmark::Counter::kIsIterationInvariantRate |
                                                                     benchmark::Counter::kInvert);
}

void BM_AmobsOffset(benchmark::State& state) {
  run_offsets(state, contour(static_cast<std::size_t>(state.range(0))), kRadius);
}
BENCHMARK(BM_AmobsOffset)
    ->Arg(25000)
    ->Arg(100000)
    ->Arg(220000)
    ->Arg(400000)
    ->Arg(1600000)
    ->Unit(benchmark::kMillisecond)
    ->MinWarmUpTime(0.5);

// Pocket passes of the Rabbit (r < 0) and one outside it, radius in counts.
void BM_AmobsRabbit(benchmark::State& state) { run_offsets(state, rabbit(), static_cast<double>(state.range(0))); }
BENCHMARK(BM_AmobsRabbit)
    ->Arg(-1000)
    ->Arg(-5000)
    ->Arg(-12000)
    ->Arg(12000)
    ->Unit(benchmark::kMillisecond)
    ->MinWarmUpTime(0.5);

void clipper_round_offset(benchmark::State& state, const std::vector<Polyline>& base, double radius) {
  ClipperLib::Paths paths;
  for (const auto& set : base) {
    ClipperLib::Path path;
    for (const auto& p : set.points) path.push_back({std::llround(p.x), std::llround(p.y)});
    paths.push_back(std::move(path));
  }
  std::size_t loops = 0;
  for (auto _ : state) {
    ClipperLib::ClipperOffset offsetter(2.0, 0.25);
    offsetter.AddPaths(paths, ClipperLib::jtRound, ClipperLib::etClosedPolygon);
    ClipperLib::Paths solution;
    offsetter.Execute(solution, radius);
    loops = solution.size();
    benchmark::DoNotOptimize(solution.data());
  }
  state.counters["loops"] = static_cast<double>(loops);
}

void BM_ClipperRoundOffset(benchmark::State& state) {
  clipper_round_offset(state, contour(static_cast<std::size_t>(state.range(0))), kRadius);
}
void BM_ClipperRabbit(benchmark::State& state) {
  clipper_round_offset(state, rabbit(), static_cast<double>(state.range(0)));
}
// Clipper grows about quadratically on dense contours (42 s CPU at 100k points here), so it stops at 100k.
BENCHMARK(BM_ClipperRoundOffset)->Arg(25000)->Arg(100000)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_ClipperRabbit)->Arg(-5000)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

int main(int argc, char** argv) {
  // As the vepro command does: otherwise every call of a large offset pays the kernel's page faults for fresh
  // pages again, which on this VM costs more than the offset itself.
  vepro::amobs::keep_freed_memory();
  if (!std::ifstream(VEPRO_RABBIT_SVG)) {
    std::cerr << "amobs_bench: error: " << VEPRO_RABBIT_SVG << ": cannot open the Rabbit drawing\n";
    return 1;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
