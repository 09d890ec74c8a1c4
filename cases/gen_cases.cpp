// vepro_gen_cases: writes the data of all five thesis cases (Rabbit, Flower, Sphere, Bottle, Handset) into a folder.
#include "cases/finishing.h"
#include "cases/pocketing.h"
#include "export/progress.h"
#include "drawing/svg_import.h"

#include <CLI/CLI.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

namespace {

using namespace vepro::cases;
namespace drawing = vepro::drawing;
namespace output = vepro::output;

// Drawing sizes are the feature sizes of Table 5-7; the steps give base curves of Table 5-10's scale.
struct Drawing {
  const char* name;
  double size_mm, step_um;
  std::vector<PocketSequence> sequences;
};

CaseData pocketing_case(const Drawing& drawing, const std::filesystem::path& folder) {
  const std::filesystem::path file = folder / drawing.name / (std::string(drawing.name) + ".svg");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot open for reading");
  std::ostringstream text;
  text << in.rdbuf();
  try {
    return make_pocketing_case(drawing.name, drawing::import_svg(text.str(), {drawing.size_mm, kCountsPerMm, drawing.step_um}),
                               drawing.sequences);
  } catch (const drawing::SvgError& e) {
    throw std::runtime_error(file.string() + ":" + std::to_string(e.where.line) + ":" + std::to_string(e.where.column) +
                             ": " + e.what());
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Writes the Rabbit, Flower, Sphere, Bottle and Handset case data (CSV, counts) into a folder"};
  std::string output, drawings = VEPRO_CASES_DRAWINGS;
  app.add_option("-o,--output", output, "output folder (one sub-folder per case)")->required();
  app.add_option("--drawings", drawings, "folder holding rabbit/rabbit.svg and flower/flower.svg (default: the source tree's examples/cases)");
  CLI11_PARSE(app, argc, argv);

  const std::vector<Drawing> pocketing{{"rabbit", 244.1, 7.47, rabbit_sequences()},
                                       {"flower", 189.4, 6.01, flower_sequences()}};
  try {
    output::ProgressBar progress("cases", 5);
    for (const Drawing& d : pocketing) {
      write_case(pocketing_case(d, drawings), output);
      progress.advance();
    }
    for (auto make : {make_sphere, make_bottle, make_handset}) {
      write_case(make(), output);
      progress.advance();
    }
  } catch (const std::exception& e) {
    std::cerr << "vepro_gen_cases: error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
