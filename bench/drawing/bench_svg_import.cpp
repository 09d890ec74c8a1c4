// Import of a 1 MB SVG: a sheet of corpus icons (Tabler outline and filled, Bootstrap) side by side as nested
// <svg> elements, 1:1 at 1000 counts/mm; the document reading alone and the whole import at three steps.
#include "drawing/svg_import.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

namespace {

namespace fs = std::filesystem;
namespace drawing = vepro::drawing;

// Every k-th icon of each folder in sorted order, until the sheet holds 1,000,000 bytes of icons.
const std::string& sheet() {
  static const std::string text = [] {
    std::ostringstream out;
    out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"1200\" height=\"1200\" viewBox=\"0 0 1200 1200\">\n";
    std::size_t bytes = 0, n = 0;
    for (const auto& [folder, k] : {std::pair{"tabler_icons/icons/outline", 3}, {"tabler_icons/icons/filled", 2},
                                    {"bootstrap-icons/icons", 2}}) {
      const fs::path dir = fs::path(VEPRO_CORPUS_DIR) / folder;
      if (!fs::is_directory(dir)) {
        std::cerr << dir << " is missing: run scripts/fetch-corpus.sh\n";
        std::exit(1);
      }
      std::vector<fs::path> files;
      for (const auto& e : fs::directory_iterator(dir)) files.push_back(e.path());
      std::sort(files.begin(), files.end());
      for (std::size_t i = 0; i < files.size() && bytes < 1'000'000; i += k) {
        std::ifstream in(files[i]);
        std::ostringstream icon;
        icon << in.rdbuf();
        std::string s = icon.str();
        s = s.substr(s.find("<svg"));
        s.insert(4, " x=\"" + std::to_string(n % 50 * 24) + "\" y=\"" + std::to_string(n / 50 * 24) + "\"");
        out << s << '\n';
        bytes += s.size(), ++n;
      }
    }
    out << "</svg>\n";
    return out.str();
  }();
  return text;
}

void BM_ReadDocument(benchmark::State& state) {
  std::size_t shapes = 0;
  for (auto _ : state) shapes = drawing::read_drawing(sheet(), {}).shapes.size();
  state.counters["bytes"] = static_cast<double>(sheet().size());
  state.counters["shapes"] = static_cast<double>(shapes);
}
BENCHMARK(BM_ReadDocument)->Unit(benchmark::kMillisecond);

void BM_ImportSheet(benchmark::State& state) {
  const drawing::ImportOptions options{0, 1000, static_cast<double>(state.range(0))};
  std::size_t points = 0, sets = 0;
  for (auto _ : state) {
    const auto result = drawing::import_svg(sheet(), options);
    sets = result.size(), points = 0;
    for (const auto& set : result) points += set.points.size();
  }
  state.counters["bytes"] = static_cast<double>(sheet().size());
  state.counters["sets"] = static_cast<double>(sets);
  state.counters["points"] = static_cast<double>(points);
}
BENCHMARK(BM_ImportSheet)->ArgName("step_um")->Arg(10)->Arg(50)->Arg(100)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
