// `vepro plot`: top, front, side and isometric views of a setpoint stream with axes, legend and title (PNG, SVG,
// PDF through cairo), optionally one pass or one level; `--table` prints the Table 5-10 style size summary.
#include "command.h"
#include "input_file.h"

#include "cases/plot.h"
#include "cases/progress.h"
#include "cases/summary_table.h"

#include <fstream>
#include <iostream>
#include <sstream>

namespace {

using namespace vepro::cases;

struct PlotArgs {
  std::string stream, output, table, view, stock;
  bool png = false, pdf = false;
  PlotOptions options;
};

int print_table(const PlotArgs& args) {
  std::ifstream in;
  if (!vepro::cli::open_input(in, "plot", args.table)) return vepro::cli::kExitInputError;
  try {
    std::cout << format_size_table(read_size_rows(in));
  } catch (const std::exception& e) {
    std::cerr << "vepro plot: error: " << args.table << ": " << e.what() << '\n';
    return vepro::cli::kExitInputError;
  }
  return vepro::cli::kExitOk;
}

bool is_image_file(const std::string& name) {
  for (const char* ext : {".png", ".svg", ".pdf"})
    if (name.size() > 4 && name.compare(name.size() - 4, 4, ext) == 0) return true;
  return false;
}

std::optional<Box> parse_stock(const std::string& text) {
  Box box;
  std::istringstream in(text);
  char comma = ',';
  for (int k = 0; k < 6; ++k) {
    double& v = k < 3 ? box.min[k] : box.max[k - 3];
    if (!(in >> v) || (k < 5 && !(in >> comma)) || comma != ',') return std::nullopt;
  }
  if (in >> comma) return std::nullopt;
  return box;
}

// One file when -o names one (its extension picks the format), else <prefix>-<view>.svg (.png, .pdf) per view.
int plot_stream(PlotArgs& args) {
  using namespace vepro::cli;
  std::vector<StreamPoint> stream;
  if (!read_stream_file(stream, "plot", args.stream)) return kExitInputError;
  std::vector<View> views{View::kTop, View::kIsometric, View::kFront};
  if (!args.view.empty()) views = {*parse_view(args.view)};
  if (!args.stock.empty()) args.options.stock = parse_stock(args.stock);
  std::vector<std::string> extensions{".svg"};
  if (args.png) extensions.push_back(".png");
  if (args.pdf) extensions.push_back(".pdf");
  const bool one_file = is_image_file(args.output);
  if (one_file) views.resize(1), extensions = {""};
  try {
    ProgressBar progress("plot", views.size());
    for (View view : views) {
      const Picture picture = project(stream, view, args.options);
      for (const std::string& ext : extensions)
        render(picture, one_file ? args.output : args.output + "-" + view_name(view) + ext);
      progress.advance();
    }
  } catch (const std::invalid_argument& e) {
    std::cerr << "vepro plot: error: " << args.stream << ": " << e.what() << '\n';
    return kExitInputError;
  } catch (const std::exception& e) {  // a file that cannot be written, or out of memory on a huge stream
    std::cerr << "vepro plot: error: " << e.what() << '\n';
    return kExitInputError;
  }
  return kExitOk;
}

vepro::cli::RegisterCommand reg{66, [](CLI::App& app, int& rc) {
  static PlotArgs args;
  auto* sub = app.add_subcommand("plot", "Plot a setpoint stream (views with axes in mm, legend, title) or print a size table");
  sub->add_option("stream", args.stream, "setpoint stream CSV (t,x,y,z,...,plc,rapid)");
  sub->add_option("-o,--output", args.output,
                  "FILE.png|.svg|.pdf: one view into that file; otherwise a prefix: <prefix>-top|iso|front.svg");
  sub->add_option("--view", args.view, "only this view: top, front, side (Y-Z from +X) or iso")
      ->check(CLI::IsMember({"top", "front", "side", "iso"}));
  sub->add_option("--pass", args.options.pass,
                  "only pass N (1-based; a pass is a run of feed moves between rapids, docs/formats.md)")->check(CLI::PositiveNumber);
  sub->add_option("--level", args.options.level, "only level N (1 = highest; the passes whose lowest Z is that level's)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--title", args.options.title, "title before the view's name, e.g. the case");
  sub->add_option("--stock", args.stock, "stock outline X0,Y0,Z0,X1,Y1,Z1 (mm, two opposite corners)")
      ->check([](const std::string& s) { return parse_stock(s) ? std::string() : "expected six numbers X0,Y0,Z0,X1,Y1,Z1"; });
  sub->add_option("--cpm", args.options.counts_per_mm, "encoder counts per mm of the stream (default 1000)")->check(CLI::PositiveNumber);
  sub->add_flag("--png", args.png, "with a prefix: also write PNG images");
  sub->add_flag("--pdf", args.pdf, "with a prefix: also write PDF files");
  sub->add_option("--width", args.options.width, "image width, pixels")->check(CLI::Range(320, 8192));
  sub->add_option("--height", args.options.height, "image height, pixels")->check(CLI::Range(240, 8192));
  sub->add_option("--table", args.table,
                  "print the size table of a CSV (case,base_commands,base_bytes,compressed_bytes,stream_commands,"
                  "stream_bytes[,image_bytes][,zstd_bytes]) instead of plotting");
  sub->callback([sub, &rc] {
    if (!args.table.empty()) {
      rc = print_table(args);
    } else if (args.stream.empty() || args.output.empty()) {
      std::cerr << "vepro plot: error: needs a stream file and -o file or prefix (or --table file)\n" << sub->help();
      rc = vepro::cli::kExitUsage;
    } else {
      rc = plot_stream(args);
    }
  });
}};

}  // namespace
