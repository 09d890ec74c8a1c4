// `vepro import`: an SVG drawing's filled region to AMOBS base sets in counts (CSV set,x,y), see docs/reference/import.md.
#include "command.h"
#include "file_error.h"
#include "file_options.h"
#include "input_file.h"
#include "job_options.h"
#include "number_option.h"
#include "output_file.h"

#include "drawing/svg_import.h"

#include <fstream>
#include <iostream>
#include <sstream>

namespace {

struct ImportArgs {
  std::string input, output, strokes = "outline";
  vepro::drawing::ImportOptions options;
};

int run_import(ImportArgs& args) {
  using namespace vepro::cli;
  std::ifstream in;
  if (!open_input(in, "import", args.input)) return kExitInputError;
  std::ostringstream text;
  text << in.rdbuf();
  args.options.warn = [&](const vepro::drawing::SvgWarning& w) {
    std::cerr << args.input << ':' << w.where.line << ':' << w.where.column << ": warning: " << w.message << '\n';
  };
  try {
    const auto sets = vepro::drawing::import_svg(text.str(), args.options);
    OutputFile out(args.output);
    if (out.is_open()) vepro::drawing::write_base_csv(out.stream(), sets);
    if (!out.is_open() || !out.finish()) {
      std::cerr << "vepro import: error: " << out.name() << ": cannot write: " << (out.is_open() ? errno_text() : out.why()) << '\n';
      return kExitInputError;
    }
  } catch (const vepro::drawing::SvgError& e) {
    std::cerr << args.input << ':' << e.where.line << ':' << e.where.column << ": error: " << e.what() << '\n';
    return kExitInputError;
  } catch (const std::invalid_argument& e) {
    std::cerr << "vepro import: error: " << e.what() << '\n';
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "vepro import: error: " << args.input << ": " << e.what() << '\n';
    return kExitInputError;
  }
  return kExitOk;
}

vepro::cli::RegisterCommand reg{60, [](CLI::App& app, int& rc) {
  namespace cli = vepro::cli;
  static ImportArgs args;
  auto* sub = app.add_subcommand("import", "SVG drawing's filled region to base sets in counts (CSV set,x,y)");
  cli::add_input(*sub, "drawing", args.input, "SVG file")->required();
  auto* size = cli::add_number(*sub, "--size", args.options.size_mm,
                               "scale so the region's larger extent is this many mm (default: 1:1 at the drawing's size)", cli::real(0.1, 2000, "mm"));
  cli::add_number(*sub, "--scale", args.options.scale, "the drawing's physical size times this", cli::real(0.001, 1000, ""))->excludes(size);
  cli::add_choice(*sub, "--strokes", args.strokes, "stroked elements: outline (material), centerline (open sets) or ignore",
                  {"outline", "centerline", "ignore"});
  cli::add_number(*sub, "--cpm", args.options.counts_per_mm, "encoder counts per mm (as vepro pocket)", cli::ranges::counts_per_mm());
  cli::add_number(*sub, "--step", args.options.step_um, "arc-length sampling step (as vepro pocket)", cli::real(0.01, 10000, "um"));
  cli::add_output(*sub, "-o,--output", args.output, "output CSV (set,x,y; - for standard output)")->required();
  // A step below one count would make consecutive samples coincide: --step and --cpm together, before any work.
  cli::after_parse(*sub, [] {
    if (args.options.step_um / 1000 * args.options.counts_per_mm < 1)
      cli::refuse("import", "--step", cli::default_text_of(args.options.step_um),
                  "is less than one count at --cpm " + cli::default_text_of(args.options.counts_per_mm) + " (at least " +
                      cli::default_text_of(1000 / args.options.counts_per_mm) + " um)");
  });
  sub->callback([&rc] {
    args.options.strokes = cli::strokes_of(args.strokes);
    rc = run_import(args);
  });
}};

}  // namespace
