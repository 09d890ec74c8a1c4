// `vepro gcode`: exports the setpoint stream CSV of `vepro run` as G-code (G0 rapid, G1 cutting moves, mm).
#include "command.h"
#include "file_error.h"
#include "input_file.h"
#include "output_file.h"

#include "cases/gcode.h"
#include "cases/stream_csv.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <iostream>

namespace {

struct GcodeArgs {
  std::string stream, output;
  vepro::cases::GcodeOptions options;
  double clearance_z = std::numeric_limits<double>::quiet_NaN();  // mm
};

int export_gcode(const GcodeArgs& args) {
  using namespace vepro::cli;
  std::ifstream in;
  if (!open_input(in, "gcode", args.stream)) return kExitInputError;
  if (!output_spares_inputs("gcode", "-o", args.output, {&args.stream})) return kExitUsage;
  OutputFile out(args.output);
  if (!out.is_open()) {
    std::cerr << "vepro gcode: error: " << args.output << ": cannot open for writing: " << out.why() << '\n';
    return kExitInputError;
  }
  try {
    vepro::cases::GcodeOptions options = args.options;
    if (!std::isnan(args.clearance_z)) options.clearance_z = std::llround(args.clearance_z * options.counts_per_mm);
    vepro::cases::write_gcode(in, out.stream(), options);
  } catch (const vepro::cases::StreamCsvError& e) {
    std::cerr << "vepro gcode: error: " << args.stream << ":" << e.line << ": " << e.what() << '\n';
    return kExitInputError;
  }
  if (!out.finish()) {
    std::cerr << "vepro gcode: error: " << out.name() << ": cannot write: " << errno_text() << '\n';
    return kExitInputError;
  }
  return kExitOk;
}

vepro::cli::RegisterCommand reg{67, [](CLI::App& app, int& rc) {
  static GcodeArgs args;
  auto* sub = app.add_subcommand("gcode", "Export a setpoint stream CSV (of `vepro run`) as G-code: G0 rapid, G1 cutting moves, mm");
  sub->add_option("stream", args.stream, "setpoint stream CSV (t,x,y,z,plc,rapid,event)")->required();
  sub->add_option("-o,--output", args.output, "output G-code file (.ngc; - for standard output)")->required();
  sub->add_option("--cpm", args.options.counts_per_mm, "encoder counts per mm of the stream (the cases: 1000)")
      ->check(CLI::Range(1.0, 1e9));
  sub->add_option("--feed", args.options.feed_mm_per_min, "feed rate F of the G1 moves, mm/min (default 1000)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--plunge-feed", args.options.plunge_feed_mm_per_min, "feed of descents and Z-only moves, mm/min (default: --feed)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--clearance-z", args.clearance_z,
                  "absolute Z of the clearance plane, mm: G0 only for rapid moves wholly at or above it, G1 below");
  sub->callback([&rc] {
    try {
      rc = export_gcode(args);
    } catch (const std::exception& e) {  // e.g. out of memory
      std::cerr << "vepro gcode: error: " << args.stream << ": " << e.what() << '\n';
      rc = vepro::cli::kExitInputError;
    }
  });
}};

}  // namespace
