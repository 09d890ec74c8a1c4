// `vepro import`: an SVG path drawing to AMOBS base sets in counts (CSV set,x,y), see docs/cases.md.
#include "command.h"

#include "cases/svg_import.h"

#include <fstream>
#include <iostream>
#include <sstream>

namespace {

struct ImportArgs {
  std::string input, output;
  vepro::cases::ImportOptions options;
};

int run_import(const ImportArgs& args) {
  using namespace vepro::cli;
  std::ifstream in(args.input, std::ios::binary);
  if (!in) {
    std::cerr << "vepro import: error: " << args.input << ": cannot open for reading\n";
    return kExitInputError;
  }
  std::ostringstream text;
  text << in.rdbuf();
  try {
    const auto sets = vepro::cases::import_svg(text.str(), args.options);
    std::ofstream out(args.output, std::ios::binary);
    vepro::cases::write_base_csv(out, sets);
    out.close();
    if (!out) {
      std::cerr << "vepro import: error: " << args.output << ": cannot write\n";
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
  static ImportArgs args;
  auto* sub = app.add_subcommand("import", "SVG path drawing to base sets in counts (CSV set,x,y)");
  sub->add_option("drawing", args.input, "SVG file with <path> elements")->required();
  sub->add_option("--size", args.options.size_mm, "larger extent of the drawing after scaling, mm")->required();
  sub->add_option("--cpm", args.options.counts_per_mm, "encoder counts per mm")->required();
  sub->add_option("--step", args.options.step_um, "arc-length sampling step, micrometres")->required();
  sub->add_option("-o,--output", args.output, "output CSV (set,x,y)")->required();
  sub->callback([&rc] { rc = run_import(args); });
}};

}  // namespace
