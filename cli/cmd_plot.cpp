// `vepro plot`: top, isometric and front views of a setpoint stream (SVG, optional PNG); `--table` prints the
// Table 5-10 style size summary.
#include "command.h"

#include "cases/plot.h"
#include "cases/progress.h"
#include "cases/summary_table.h"

#include <fstream>
#include <iostream>

namespace {

using namespace vepro::cases;

struct PlotArgs {
  std::string stream, prefix, table;
  bool png = false;
  PlotOptions options;
};

int print_table(const PlotArgs& args) {
  std::ifstream in(args.table);
  if (!in) {
    std::cerr << "vepro plot: error: " << args.table << ": cannot open for reading\n";
    return vepro::cli::kExitInputError;
  }
  try {
    std::cout << format_size_table(read_size_rows(in));
  } catch (const std::exception& e) {
    std::cerr << "vepro plot: error: " << args.table << ": " << e.what() << '\n';
    return vepro::cli::kExitInputError;
  }
  return vepro::cli::kExitOk;
}

int cannot_write(const std::string& file) {
  std::cerr << "vepro plot: error: " << file << ": cannot write\n";
  return vepro::cli::kExitInputError;
}

// Writes <prefix>-<view>.svg (and .png) for the three views.
int plot_stream(const PlotArgs& args) {
  using namespace vepro::cli;
  std::ifstream in(args.stream);
  if (!in) {
    std::cerr << "vepro plot: error: " << args.stream << ": cannot open for reading\n";
    return kExitInputError;
  }
  std::vector<StreamPoint> stream;
  try {
    stream = read_stream_csv(in);
  } catch (const StreamCsvError& e) {
    std::cerr << "vepro plot: error: " << args.stream << ":" << e.line << ": " << e.what() << '\n';
    return kExitInputError;
  }
  if (stream.size() < 2) {
    std::cerr << "vepro plot: error: " << args.stream << ": needs at least two setpoints to draw a move\n";
    return kExitInputError;
  }
  ProgressBar progress("plot", 3);
  for (View view : {View::kTop, View::kIsometric, View::kFront}) {
    const Picture picture = project(stream, view, args.options);
    const std::string base = args.prefix + "-" + view_name(view);
    std::ofstream svg(base + ".svg", std::ios::binary);
    svg << to_svg(picture);
    svg.close();
    if (!svg) return cannot_write(base + ".svg");
    if (args.png) {
      std::ofstream png(base + ".png", std::ios::binary);
      write_png(png, rasterize(picture));
      png.close();
      if (!png) return cannot_write(base + ".png");
    }
    progress.advance();
  }
  return kExitOk;
}

vepro::cli::RegisterCommand reg{66, [](CLI::App& app, int& rc) {
  static PlotArgs args;
  auto* sub = app.add_subcommand("plot", "Plot a setpoint stream (top/iso/front, cutting red, rapid blue) or print a size table");
  sub->add_option("stream", args.stream, "setpoint stream CSV (t,x,y,z,...,plc,rapid)");
  sub->add_option("-o,--output", args.prefix, "output prefix: writes <prefix>-top|iso|front.svg");
  sub->add_flag("--png", args.png, "also write PNG images");
  sub->add_option("--width", args.options.width, "image width, pixels")->check(CLI::Range(64, 8192));
  sub->add_option("--height", args.options.height, "image height, pixels")->check(CLI::Range(64, 8192));
  sub->add_option("--table", args.table,
                  "print the size table of a CSV (case,base_commands,base_bytes,compressed_bytes,stream_commands,"
                  "stream_bytes[,image_bytes][,zstd_bytes]) instead of plotting");
  sub->callback([sub, &rc] {
    if (!args.table.empty()) {
      rc = print_table(args);
    } else if (args.stream.empty() || args.prefix.empty()) {
      std::cerr << "vepro plot: error: needs a stream file and -o prefix (or --table file)\n" << sub->help();
      rc = vepro::cli::kExitUsage;
    } else {
      try {
        rc = plot_stream(args);
      } catch (const std::exception& e) {  // e.g. out of memory on a huge stream
        std::cerr << "vepro plot: error: " << args.stream << ": " << e.what() << '\n';
        rc = vepro::cli::kExitInputError;
      }
    }
  });
}};

}  // namespace
