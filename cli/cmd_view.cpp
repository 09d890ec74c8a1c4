// `vepro view`: a setpoint stream (and its base curves) as one self-contained HTML page with a 3D viewer.
#include "command.h"
#include "file_error.h"
#include "input_file.h"

#include "cases/viewer.h"

#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>

namespace {

using namespace vepro::cases;

struct ViewArgs {
  std::string stream, output, base;
  double base_z = std::numeric_limits<double>::quiet_NaN();  // mm
  ViewerOptions options;
};

int write_page(ViewArgs& args) {
  using namespace vepro::cli;
  std::vector<StreamPoint> stream;
  if (!read_stream_file(stream, "view", args.stream)) return kExitInputError;
  if (!args.base.empty()) {
    std::ifstream base;
    if (!open_input(base, "view", args.base)) return kExitInputError;
    // XY base curves lie at --base-z, by default the deepest feed move (the pocket's floor).
    double z = args.base_z * args.options.counts_per_mm;
    if (std::isnan(z)) {
      z = std::numeric_limits<double>::infinity();
      for (std::size_t i = 1; i < stream.size(); ++i)
        if (!stream[i].rapid) z = std::min(z, double(stream[i].z));
      if (!std::isfinite(z)) z = 0;
    }
    try {
      args.options.base = read_base_curves(base, z);
    } catch (const std::invalid_argument& e) {
      std::cerr << "vepro view: error: " << args.base << ": " << e.what() << '\n';
      return kExitInputError;
    }
  }
  std::ofstream out(args.output, std::ios::binary);
  if (!out) {
    std::cerr << "vepro view: error: " << args.output << ": cannot open for writing: " << errno_text() << '\n';
    return kExitInputError;
  }
  try {
    write_viewer(out, stream, args.options);
  } catch (const std::invalid_argument& e) {
    std::cerr << "vepro view: error: " << args.stream << ": " << e.what() << '\n';
    return kExitInputError;
  }
  out.close();
  if (!out) {
    std::cerr << "vepro view: error: " << args.output << ": cannot write: " << errno_text() << '\n';
    return kExitInputError;
  }
  return kExitOk;
}

vepro::cli::RegisterCommand reg{68, [](CLI::App& app, int& rc) {
  static ViewArgs args;
  auto* sub = app.add_subcommand("view", "Write a 3D viewer of a setpoint stream: one self-contained HTML page (three.js inside)");
  sub->add_option("stream", args.stream, "setpoint stream CSV (t,x,y,z,plc,rapid,event)")->required();
  sub->add_option("-o,--output", args.output, "output page (.html)")->required();
  sub->add_option("--base", args.base, "base curves to show: base.csv (set,x,y or set,x,z counts) of the job");
  sub->add_option("--base-z", args.base_z, "Z of XY base curves, mm (default: the deepest feed move)");
  sub->add_option("--title", args.options.title, "title of the page, e.g. the case");
  sub->add_option("--cpm", args.options.counts_per_mm, "encoder counts per mm of the stream (default 1000)")
      ->check(CLI::Range(1.0, 1e9));
  sub->add_option("--max-points", args.options.max_vertices,
                  "at most this many points drawn (display only: figures and readout cover the whole stream)")
      ->check(CLI::Range(1000, 50000000));
  sub->callback([&rc] { rc = write_page(args); });
}};

}  // namespace
