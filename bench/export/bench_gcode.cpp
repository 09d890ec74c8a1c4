// G-code export of a stream at several tolerances: lines, bytes and CPU time of fitting lines and arcs.
// Usage: bench_gcode [stream.csv [clearance_z_mm [feed plunge_feed]]]; default: the main job's out/rabbit/stream.csv.
#include "export/gcode.h"

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <sstream>
#include <string>

int main(int argc, char** argv) {
  const std::string stream = argc > 1 ? argv[1] : std::string(VEPRO_SOURCE_DIR) + "/out/rabbit/stream.csv";
  std::ifstream in(stream, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "bench_gcode: %s: cannot open (./scripts/main.sh writes out/rabbit)\n", stream.c_str());
    return 1;
  }
  std::ostringstream text;
  text << in.rdbuf();
  const std::string csv = text.str();
  vepro::output::GcodeOptions options;
  options.clearance_z = static_cast<std::int64_t>((argc > 2 ? std::stod(argv[2]) : 22.0) * 1000);  // the main job: stock top 20 + 2
  options.feed_mm_per_min = argc > 3 ? std::stod(argv[3]) : 1200;
  options.plunge_feed_mm_per_min = argc > 4 ? std::stod(argv[4]) : 400;
  std::printf("%s\n%12s %10s %12s %12s\n", stream.c_str(), "tolerance", "lines", "bytes", "cpu (s)");
  for (const double tolerance : {0.0, 0.001, 0.002, 0.005, 0.01, 0.02, 0.05}) {
    options.tolerance_mm = tolerance;
    double best = 1e9;
    std::string program;
    for (int repeat = 0; repeat < 3; ++repeat) {  // the least of three: the machine is shared
      std::istringstream source(csv);
      std::ostringstream out;
      const std::clock_t start = std::clock();
      vepro::output::write_gcode(source, out, options);
      best = std::min(best, double(std::clock() - start) / CLOCKS_PER_SEC);
      program = out.str();
    }
    std::printf("%12.3f %10zu %12zu %12.3f\n", tolerance, static_cast<std::size_t>(std::count(program.begin(), program.end(), '\n')),
                program.size(), best);
  }
  return 0;
}
