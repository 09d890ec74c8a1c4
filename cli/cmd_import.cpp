// `vepro import`: an SVG drawing's filled region to AMOBS base sets in counts (CSV set,x,y), see docs/cases.md.
#include "command.h"
#include "input_file.h"
#include "output_file.h"

#include "cases/svg_import.h"

#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

namespace {

struct ImportArgs {
  std::string input, output;
  vepro::cases::ImportOptions options;
};

int run_import(ImportArgs& args) {
  using namespace vepro::cli;
  if (!output_spares_inputs("import", "-o", args.output, {&args.input})) return kExitUsage;
  std::ifstream in;
  if (!open_input(in, "import", args.input)) return kExitInputError;
  std::ostringstream text;
  text << in.rdbuf();
  args.options.warn = [&](const vepro::cases::SvgWarning& w) {
    std::cerr << args.input << ':' << w.where.line << ':' << w.where.column << ": warning: " << w.message << '\n';
  };
  try {
    const auto sets = vepro::cases::import_svg(text.str(), args.options);
    OutputFile out(args.output);
    if (out.is_open()) vepro::cases::write_base_csv(out.stream(), sets);
    if (!out.is_open() || !out.finish()) {
      std::cerr << "vepro import: error: " << out.name() << ": cannot write\n";
      return kExitInputError;
    }
  } catch (const vepro::cases::SvgError& e) {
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
  using vepro::cases::Strokes;
  static ImportArgs args;
  auto* sub = app.add_subcommand("import", "SVG drawing's filled region to base sets in counts (CSV set,x,y)");
  sub->add_option("drawing", args.input, "SVG file")->required();
  auto* size = sub->add_option("--size", args.options.size_mm,
                               "scale so the region's larger extent is this many mm (default: 1:1 at the drawing's size)");
  sub->add_option("--scale", args.options.scale, "the drawing's physical size times this")->excludes(size);
  sub->add_option("--strokes", args.options.strokes, "stroked elements: outline (material), centerline (open sets) or ignore")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, Strokes>{{"ignore", Strokes::ignore}, {"outline", Strokes::outline},
                                         {"centerline", Strokes::centerline}}))
      ->default_str("outline");
  sub->add_option("--cpm", args.options.counts_per_mm, "encoder counts per mm (as vepro pocket)")->capture_default_str();
  sub->add_option("--step", args.options.step_um, "arc-length sampling step, micrometres (as vepro pocket)")->capture_default_str();
  sub->add_option("-o,--output", args.output, "output CSV (set,x,y; - for standard output)")->required();
  sub->callback([&rc] { rc = run_import(args); });
}};

}  // namespace
