// `vepro view`: a setpoint stream (and its base curves) as one self-contained HTML page with a 3D viewer.
#include "command.h"
#include "file_error.h"
#include "file_options.h"
#include "input_file.h"
#include "output_file.h"
#include "number_option.h"

#include "export/viewer.h"

#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>

namespace {

namespace output = vepro::output;

struct ViewArgs {
  std::string stream, output, base;
  double base_z = std::numeric_limits<double>::quiet_NaN();  // mm
  output::ViewerOptions options;
};

int write_page(ViewArgs& args) {
  using namespace vepro::cli;
  std::vector<output::StreamPoint> stream;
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
      args.options.base = output::read_base_curves(base, z);
    } catch (const std::invalid_argument& e) {
      std::cerr << "vepro view: error: " << args.base << ": " << e.what() << '\n';
      return kExitInputError;
    }
  }
  OutputFile out(args.output);
  if (!out.is_open()) {
    std::cerr << "vepro view: error: " << out.name() << ": cannot open for writing: " << out.why() << '\n';
    return kExitInputError;
  }
  try {
    output::write_viewer(out.stream(), stream, args.options);
  } catch (const std::invalid_argument& e) {
    std::cerr << "vepro view: error: " << args.stream << ": " << e.what() << '\n';
    return kExitInputError;
  }
  if (!out.finish()) {
    std::cerr << "vepro view: error: " << out.name() << ": cannot write: " << errno_text() << '\n';
    return kExitInputError;
  }
  return kExitOk;
}

vepro::cli::RegisterCommand reg{68, [](CLI::App& app, int& rc) {
  static ViewArgs args;
  auto* sub = app.add_subcommand("view", "Write a 3D viewer of a setpoint stream: one self-contained HTML page (three.js inside)");
  vepro::cli::add_input(*sub, "stream", args.stream, "setpoint stream CSV (t,x,y,z,plc,rapid,event)")->required();
  vepro::cli::add_output(*sub, "-o,--output", args.output, "output page (.html; - for standard output)")->required();
  vepro::cli::add_input(*sub, "--base", args.base, "base curves to show: base.csv (set,x,y or set,x,z counts) of the job");
  namespace cli = vepro::cli;
  cli::add_number(*sub, "--base-z", args.base_z, "Z of XY base curves (default: the deepest feed move)", cli::ranges::height_mm());
  sub->add_option("--title", args.options.title, "title of the page, e.g. the case");
  cli::add_number(*sub, "--cpm", args.options.counts_per_mm, "encoder counts per mm of the stream", cli::ranges::counts_per_mm());
  cli::add_number(*sub, "--max-points", args.options.max_vertices,
                  "at most this many points drawn (display only: figures and readout cover the whole stream)", cli::whole(1000, 50000000));
  sub->callback([&rc] { rc = write_page(args); });
}};

}  // namespace
