// `vepro run`: runs a .vbin on the VM and writes its setpoint stream (csv, hal or bin), with a summary.
#include "command.h"
#include "file_error.h"
#include "file_options.h"
#include "interrupt.h"
#include "output_file.h"
#include "number_option.h"
#include "program_file.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>

#include "debugger/tracer.h"
#include "object/vbin.h"
#include "peripherals/feed.h"
#include "peripherals/setpoint_io.h"
#include "vm/machine.h"

namespace vepro::cli {
namespace {

struct RunOptions {
  std::string input;
  std::string output;
  std::string format = "csv";
  int kernels = 1 + static_cast<int>(isa::kMaxKernel);
  uint64_t max_steps = 1'000'000'000;
  uint64_t max_setpoints = 10'000'000;  // ~190 MB of 3-axis CSV; 2.5 times the thesis's longest stream (3.9 M)
  std::optional<Quantity> feed;        // a fraction of f_max, or per mille (suffixed) with a ‰ suffix
  std::optional<double> feed_per_mille;  // per mille
  std::string safe_z;
  bool serial = false;
  std::string trace;  // one line per instruction, on the debugger's single-threaded schedule
};

// Progress on a terminal: setpoints so far, redrawn a few times a second.
class Progress : public periph::SetpointSink {
 public:
  explicit Progress(periph::SetpointSink& next) : next_(next), shown_(isatty(STDERR_FILENO) != 0) {}
  void write(const periph::SetpointBlock& block) override {
    next_.write(block);
    rows_ += block.size();
    if (!shown_) return;
    auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(250)) return;
    last_ = now;
    std::fprintf(stderr, "\rvepro run: %.1f M setpoints ...", static_cast<double>(rows_) / 1e6);
    drawn_ = true;
  }
  void clear() {
    if (drawn_) std::fprintf(stderr, "\r%60s\r", "");
  }

 private:
  periph::SetpointSink& next_;
  bool shown_;
  bool drawn_ = false;
  uint64_t rows_ = 0;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

// Passes at most `limit` setpoints on (0: any number), in whole rows. Past the limit, or once SIGINT or SIGTERM
// came, it takes nothing more and asks the VM to stop (the machine still hands over its last block as it ends).
class BoundedSink : public periph::SetpointSink {
 public:
  BoundedSink(periph::SetpointSink& next, uint64_t limit) : next_(next), limit_(limit) {}
  void write(const periph::SetpointBlock& block) override {
    if (stopped_ || interrupted()) {
      stopped_ = true;
      return;
    }
    if (limit_ == 0 || rows_ + block.size() <= limit_) {
      next_.write(block);
      rows_ += block.size();
      return;
    }
    write_head(block, static_cast<size_t>(limit_ - rows_));
    limited_ = stopped_ = true;
    request_stop();
  }
  // Whether the program went on past the limit.
  bool limited() const { return limited_; }
  uint64_t rows() const { return rows_; }

 private:
  void write_head(const periph::SetpointBlock& block, size_t rows) {
    periph::SetpointBlock head;
    head.dim = block.dim;
    head.axes.assign(block.axes.begin(), block.axes.begin() + static_cast<std::ptrdiff_t>(rows * static_cast<size_t>(block.dim)));
    head.plc.assign(block.plc.begin(), block.plc.begin() + static_cast<std::ptrdiff_t>(rows));
    head.event.assign(block.event.begin(), block.event.begin() + static_cast<std::ptrdiff_t>(rows));
    head.flags.assign(block.flags.begin(), block.flags.begin() + static_cast<std::ptrdiff_t>(rows));
    if (rows > 0) next_.write(head);
    rows_ += rows;
  }
  periph::SetpointSink& next_;
  uint64_t limit_;
  uint64_t rows_ = 0;
  bool stopped_ = false, limited_ = false;
};

// The feed as per mille of f_max (1000 = as programmed, negative runs backwards), from `--feed F` (a fraction
// in -1..1, or F‰ per mille) or `--feed-per-mille N`, both already within their ranges.
int64_t feed_per_mille(const std::optional<Quantity>& feed, const std::optional<double>& per_mille) {
  if (feed && per_mille) throw std::invalid_argument("--feed and --feed-per-mille: give one of them");
  if (!feed && !per_mille) return periph::kFeedMax;
  const double f = per_mille ? *per_mille : feed->suffixed ? feed->value : feed->value * periph::kFeedMax;
  const int64_t rounded = std::llround(f);
  if (rounded == 0) {
    const std::string option = per_mille ? "--feed-per-mille " + default_text_of(*per_mille)
                                         : "--feed " + default_text_of(feed->value) + (feed->suffixed ? "\u2030" : "");
    throw std::invalid_argument(option + " is zero (or rounds to 0 per mille): the tool would not move");
  }
  return rounded;
}

int exit_code_of(const vm::Fault& f) {
  switch (f.kind) {
    case periph::FaultKind::kStepLimit: return kExitStepLimit;
    case periph::FaultKind::kDeadlock: return kExitDeadlock;
    default: return kExitFault;
  }
}

int run(const RunOptions& o) {
  auto input_error = [&](const std::string& file, const std::string& what) {
    std::cerr << "vepro run: error: " << file << ": " << what << '\n';
    return kExitInputError;
  };
  std::optional<object::Program> program = load_program("run", o.input);
  if (!program) return kExitInputError;

  periph::StreamFormat format;
  int64_t feed;
  vm::MachineOptions options;
  uint64_t max_setpoints = 0;
  try {
    format = periph::parse_stream_format(o.format);
    feed = feed_per_mille(o.feed, o.feed_per_mille);
    options.kernels = o.kernels;
    options.max_steps = o.max_steps;
    max_setpoints = o.max_setpoints;
    options.threaded = !o.serial;
    if (!o.safe_z.empty()) options.safe_z_register = safe_z_register(o.safe_z, *program);
  } catch (const std::invalid_argument& e) {
    std::cerr << "vepro run: error: " << e.what() << '\n';
    return kExitUsage;
  }

  std::ofstream file;
  if (!is_stdout(o.output)) {
    file.open(o.output, std::ios::binary | std::ios::trunc);
    if (!file) return input_error(o.output, "cannot open the output file: " + errno_text());
  }
  std::ostream& out = is_stdout(o.output) ? std::cout : file;
  std::ofstream trace_file;
  if (!o.trace.empty() && !is_stdout(o.trace)) {
    trace_file.open(o.trace, std::ios::trunc);
    if (!trace_file) return input_error(o.trace, "cannot open the trace file: " + errno_text());
  }
  std::ostream& trace = is_stdout(o.trace) ? std::cout : trace_file;
  const int dim = static_cast<int>(program->config.dim);
  periph::StreamWriter writer(out, format, dim);
  periph::MemorySink collected(dim);
  const bool resampling = feed != periph::kFeedMax;
  Progress progress(resampling ? static_cast<periph::SetpointSink&>(collected) : writer);
  BoundedSink bounded(progress, max_setpoints);
  catch_interrupts();
  options.cancel = &stop_requested;

  auto start = std::chrono::steady_clock::now();
  vm::RunResult result;
  try {
    if (!o.trace.empty()) {
      result = debugger::run_traced(std::move(*program), bounded, options, trace);
    } else {
      vm::Machine machine(std::move(*program), bounded, options);
      result = machine.run();
    }
  } catch (const std::invalid_argument& e) {
    progress.clear();
    return input_error(o.input, e.what());
  }
  progress.clear();
  // At feed F ‰ the stream has about 1000/|F| times the rows, all made in memory: bounded by the same limit.
  const double resampled = static_cast<double>(collected.stream.size()) * periph::kFeedMax / std::abs(static_cast<double>(feed));
  if (resampling && max_setpoints && resampled > static_cast<double>(max_setpoints)) {
    std::cerr << "vepro run: error: " << o.input << ": at feed " << feed << "/1000 the " << collected.stream.size()
              << " setpoints become about " << std::llround(resampled) << ", more than --max-setpoints " << max_setpoints
              << " (0: no limit); nothing written\n";
    return kExitStepLimit;
  }
  if (resampling) writer.write(periph::resample(collected.stream, feed));
  try {
    writer.finish();
  } catch (const std::exception& e) {
    return input_error(o.output, e.what());
  }
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const std::string output_name = is_stdout(o.output) ? "standard output" : o.output;
  std::cerr << "vepro run: " << writer.rows() << " setpoints";
  if (resampling) std::cerr << " (" << bounded.rows() << " before feed " << feed << "/1000)";
  uint64_t steps = 0;
  std::cerr << ", instructions:";
  for (size_t k = 0; k < result.instructions.size(); ++k) {
    steps += result.instructions[k];
    if (k == 0 || result.instructions[k] > 0) std::cerr << " k" << k << '=' << result.instructions[k];
  }
  std::fprintf(stderr, ", %.3f s\n", seconds);
  if (interrupted()) {
    std::cerr << "vepro run: interrupted by " << interrupt_name() << " after " << writer.rows() << " setpoints and " << steps
              << " instructions; " << output_name << " holds them in whole rows\n";
    return interrupt_exit_code();
  }
  if (bounded.limited()) {
    std::cerr << "vepro run: error: " << o.input << ": the program emits more than " << max_setpoints
              << " setpoints (--max-setpoints; 0: no limit), stopped after " << steps << " instructions; " << output_name
              << " holds the first " << bounded.rows() << " in whole rows\n";
    return kExitStepLimit;
  }
  if (result.fault) {
    std::cerr << "vepro run: error: " << o.input << ": " << result.fault->message() << '\n';
    return exit_code_of(*result.fault);
  }
  return kExitOk;
}

RegisterCommand reg{40, [](CLI::App& app, int& rc) {
  static RunOptions options;
  auto* sub = app.add_subcommand("run", "Run a VEPRO object file (.vbin) on the VM and write its setpoint stream");
  add_input(*sub, "program", options.input, "object file")->required();
  add_output(*sub, "-o,--output", options.output, "setpoint stream file (- for standard output)")->required();
  add_choice(*sub, "--format", options.format, "csv, hal (LinuxCNC halstreamer) or bin (docs/reference/formats.md)", {"csv", "hal", "bin"});
  add_number(*sub, "--kernels", options.kernels, "kernels of the machine, the master included", whole(1, 16));
  add_number(*sub, "--max-steps", options.max_steps, "instruction limit per kernel (0: none)", ranges::max_steps());
  add_number(*sub, "--max-setpoints", options.max_setpoints, "setpoints the run may write (0: none); more ends it with exit 4",
             ranges::max_steps());
  NumberRange feed = real(-1, 1, "of f_max");
  feed.suffix = "\u2030", feed.suffix_min = -1000, feed.suffix_max = 1000, feed.suffix_unit = "\u2030";
  add_number_text(*sub, "--feed", [](const Quantity& q) { options.feed = q; },
                  "feedrate: a fraction of f_max (0.5 = half speed), or per mille with a \u2030 suffix (500\u2030); negative runs backwards",
                  feed, "");
  add_number(*sub, "--feed-per-mille", options.feed_per_mille, "feedrate in per mille of f_max (500 = half speed)",
             real(-1000, 1000, "\u2030"));
  sub->add_option("--safe-z", options.safe_z, "register (number or DEF name) holding the absolute Z of rapid moves; overrides the program's SFZ declaration");
  sub->add_flag("--serial", options.serial, "run every kernel interleaved on one thread");
  add_output(*sub, "--trace", options.trace, "write one line per executed instruction with what it changed (single-threaded; - for standard output)");
  sub->callback(guarded("run", options.input, rc, [] { return run(options); }));
}};

}  // namespace
}  // namespace vepro::cli
