// `vepro plot`: top, front, side and isometric views of a setpoint stream with axes, legend and title (PNG, SVG,
// PDF through cairo), optionally one run (feed moves between rapids) or one level; `--table` prints the Table 5-10 style size summary.
#include "command.h"
#include "file_options.h"
#include "input_file.h"
#include "number_option.h"

#include "export/plot.h"
#include "export/progress.h"
#include "export/summary_table.h"

#include <filesystem>
#include <fstream>
#include <iostream>

namespace {

namespace output = vepro::output;

struct PlotArgs {
  std::string stream, output, table, view;
  std::vector<double> stock;  // X0,Y0,Z0,X1,Y1,Z1 mm, or empty
  bool png = false, pdf = false;
  output::PlotOptions options;
};

int print_table(const PlotArgs& args) {
  std::ifstream in;
  if (!vepro::cli::open_input(in, "plot", args.table)) return vepro::cli::kExitInputError;
  try {
    std::cout << output::format_size_table(output::read_size_rows(in));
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

output::Box stock_box(const std::vector<double>& corners) {
  output::Box box;
  for (int k = 0; k < 3; ++k) box.min[k] = corners[k], box.max[k] = corners[k + 3];
  return box;
}

// The files -o names: one file when it ends in .png, .svg or .pdf (the extension picks the format), else
// <prefix>-<view>.svg (.png, .pdf) per view.
std::vector<std::string> output_files(const PlotArgs& args) {
  if (is_image_file(args.output)) return {args.output};
  std::vector<output::View> views{output::View::kTop, output::View::kIsometric, output::View::kFront};
  if (!args.view.empty()) views = {*output::parse_view(args.view)};
  std::vector<std::string> files;
  for (output::View view : views) {
    files.push_back(args.output + "-" + view_name(view) + ".svg");
    if (args.png) files.push_back(args.output + "-" + view_name(view) + ".png");
    if (args.pdf) files.push_back(args.output + "-" + view_name(view) + ".pdf");
  }
  return files;
}

// -o is a file or a prefix; what could be meant as another kind of file is refused rather than taken as a prefix.
std::string output_problem(const std::string& output) {
  namespace fs = std::filesystem;
  if (output == "-") return "plots are files: give FILE.png, .svg, .pdf or a prefix";
  if (output.ends_with('/') || fs::is_directory(output)) return "names a folder: give FILE.png, .svg, .pdf or a prefix (folder/name)";
  const std::string ext = fs::path(output).extension().string();
  if (!ext.empty() && !is_image_file(output))
    return "ends in " + ext + ", an image type vepro does not write: give FILE.png, .svg or .pdf (lower case), or a prefix without an extension";
  return {};
}

int plot_stream(PlotArgs& args) {
  using namespace vepro::cli;
  std::vector<output::StreamPoint> stream;
  if (!read_stream_file(stream, "plot", args.stream)) return kExitInputError;
  std::vector<output::View> views{output::View::kTop, output::View::kIsometric, output::View::kFront};
  if (!args.view.empty()) views = {*output::parse_view(args.view)};
  if (!args.stock.empty()) args.options.stock = stock_box(args.stock);
  std::vector<std::string> extensions{".svg"};
  if (args.png) extensions.push_back(".png");
  if (args.pdf) extensions.push_back(".pdf");
  const bool one_file = is_image_file(args.output);
  if (one_file) views.resize(1), extensions = {""};
  try {
    output::ProgressBar progress("plot", views.size());
    for (output::View view : views) {
      const output::Picture picture = project(stream, view, args.options);
      for (const std::string& ext : extensions)
        output::render(picture, one_file ? args.output : args.output + "-" + view_name(view) + ext);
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
  vepro::cli::add_input(*sub, "stream", args.stream, "setpoint stream CSV (t,x,y,z,...,plc,rapid)");
  vepro::cli::add_output(*sub, "-o,--output", args.output,
                  "FILE.png|.svg|.pdf: one view into that file; otherwise a prefix without an extension: <prefix>-top|iso|front.svg",
                  [](const std::string&) { return output_files(args); });
  namespace cli = vepro::cli;
  cli::add_choice(*sub, "--view", args.view, "only this view: top, front, side (Y-Z from +X) or iso", {"top", "front", "side", "iso"});
  cli::add_number(*sub, "--pass", args.options.pass, "only run N of the stream (1-based): the Nth run of feed moves between two rapids, one or more of the planner's passes linked at depth (the option keeps its name; docs/reference/outputs.md)",
                  cli::whole(1, INT32_MAX));
  cli::add_number(*sub, "--level", args.options.level, "only level N (1 = highest; the runs whose lowest Z is that level's)",
                  cli::whole(1, INT32_MAX));
  sub->add_option("--title", args.options.title, "title before the view's name, e.g. the case");
  cli::add_number_list(*sub, "--stock", args.stock, "stock outline X0,Y0,Z0,X1,Y1,Z1 (two opposite corners)", cli::ranges::height_mm(), 6);
  cli::add_number(*sub, "--cpm", args.options.counts_per_mm, "encoder counts per mm of the stream", cli::ranges::counts_per_mm());
  sub->add_flag("--png", args.png, "with a prefix: also write PNG images");
  sub->add_flag("--pdf", args.pdf, "with a prefix: also write PDF files");
  cli::add_number(*sub, "--width", args.options.width, "image width, pixels (PNG) or points (SVG, PDF)", cli::whole(320, 8192));
  cli::add_number(*sub, "--height", args.options.height, "image height, pixels (PNG) or points (SVG, PDF)", cli::whole(240, 8192));
  cli::add_input(*sub, "--table", args.table,
                  "print the size table of a CSV (case,base_commands,base_bytes,compressed_bytes,stream_commands,"
                  "stream_bytes[,image_bytes][,zstd_bytes]) instead of plotting");
  cli::after_parse(*sub, [] {
    if (!args.output.empty() && args.table.empty())
      if (const std::string why = output_problem(args.output); !why.empty()) cli::refuse("plot", "-o", args.output, why);
  });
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
