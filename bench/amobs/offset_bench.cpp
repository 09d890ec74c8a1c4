// AMOBS offset time and peak heap vs base points K (Club-like contour, r = 5 mm), and Clipper 6's round offset
// of the same contour for comparison. Run: amobs_bench [--benchmark_filter=...]
#include "amobs/amobs.h"
#include "amobs/shapes.h"

#include <benchmark/benchmark.h>
#include <polyclipping/clipper.hpp>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <malloc.h>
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

void BM_AmobsOffset(benchmark::State& state) {
  const auto& base = contour(static_cast<std::size_t>(state.range(0)));
  std::size_t loops = 0, points = 0;
  long long peak = 0;
  for (auto _ : state) {
    peak_bytes = live_bytes.load();
    const long long before = live_bytes.load();
    const auto curves = vepro::amobs::offset(base, kRadius);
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
      benchmark::Counter(static_cast<double>(state.range(0)), benchmark::Counter::kIsIterationInvariantRate |
                                                                   benchmark::Counter::kInvert);
}
BENCHMARK(BM_AmobsOffset)
    ->Arg(25000)
    ->Arg(100000)
    ->Arg(220000)
    ->Arg(400000)
    ->Arg(1600000)
    ->Unit(benchmark::kMillisecond)
    ->MinWarmUpTime(0.5);

void BM_ClipperRoundOffset(benchmark::State& state) {
  const auto& base = contour(static_cast<std::size_t>(state.range(0)));
  ClipperLib::Path path;
  for (const auto& p : base[0].points) path.push_back({std::llround(p.x), std::llround(p.y)});
  std::size_t loops = 0;
  for (auto _ : state) {
    ClipperLib::ClipperOffset offsetter(2.0, 0.25);
    offsetter.AddPath(path, ClipperLib::jtRound, ClipperLib::etClosedPolygon);
    ClipperLib::Paths solution;
    offsetter.Execute(solution, kRadius);
    loops = solution.size();
    benchmark::DoNotOptimize(solution.data());
  }
  state.counters["loops"] = static_cast<double>(loops);
}
// Clipper grows about quadratically on dense contours (42 s CPU at 100k points here), so it stops at 100k.
BENCHMARK(BM_ClipperRoundOffset)->Arg(25000)->Arg(100000)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

int main(int argc, char** argv) {
  // Keep freed memory in the process, as the long-running VM does: otherwise every call of a large offset pays
  // the kernel's page faults for fresh pages again, which on this VM costs more than the offset itself.
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
