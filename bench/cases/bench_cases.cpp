// Import of the Rabbit drawing at Table 5-10 scale, and plotting (project + cairo PNG) a 4-million-setpoint stream.
#include "export/plot.h"
#include "drawing/svg_import.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

namespace drawing = vepro::drawing;
namespace output = vepro::output;

std::string rabbit_svg() {
  std::ifstream in(std::string(VEPRO_CASES_DRAWINGS) + "/rabbit/rabbit.svg");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void BM_ImportRabbit(benchmark::State& state) {
  const std::string svg = rabbit_svg();
  std::size_t points = 0;
  for (auto _ : state) {
    points = 0;
    for (const auto& set : drawing::import_svg(svg, {244.1, 1000, 7.47})) points += set.points.size();
    benchmark::DoNotOptimize(points);
  }
  state.counters["points"] = static_cast<double>(points);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(points));
}
BENCHMARK(BM_ImportRabbit)->Unit(benchmark::kMillisecond);

// Concentric pocketing-like rings with a rapid between them: 4,000,000 setpoints, like the Table 5-10 streams.
std::vector<output::StreamPoint> rings() {
  std::vector<output::StreamPoint> stream;
  constexpr int kRings = 40, kPerRing = 100000;
  for (int r = 0; r < kRings; ++r) {
    const double radius = 100000 - 2000.0 * r;
    for (int i = 0; i < kPerRing; ++i) {
      const double a = 2 * 3.14159265358979 * i / (kPerRing - 1);
      stream.push_back({static_cast<float>(radius * std::cos(a)), static_cast<float>(radius * std::sin(a)),
                        static_cast<float>(-1000 * (r % 2)), i == 0});
    }
  }
  return stream;
}

void BM_PlotFourMillionSetpoints(benchmark::State& state) {
  const auto stream = rings();
  const output::View view = static_cast<output::View>(state.range(0));
  const std::string png = (std::filesystem::temp_directory_path() / "vepro_bench_plot.png").string();
  std::size_t segments = 0;
  for (auto _ : state) {
    const output::Picture picture = project(stream, view);
    segments = picture.segments();
    output::render(picture, png);
  }
  state.SetLabel(output::view_name(view));
  state.counters["drawn_segments"] = static_cast<double>(segments);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(stream.size()));
}
BENCHMARK(BM_PlotFourMillionSetpoints)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
