// `vepro debug`: the step-through debugger, interactive (line editing, history) or from a script (diff-able).
#include "command.h"
#include "file_error.h"
#include "file_options.h"
#include "number_option.h"
#include "program_file.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "debugger/commands.h"
#include "debugger/line_reader.h"
#include "object/vbin.h"

namespace vepro::cli {
namespace {

struct DebugOptions {
  std::string input;
  std::string script;
  int kernels = 1 + static_cast<int>(isa::kMaxKernel);
  uint64_t max_steps = 1'000'000'000;
  std::string safe_z;
  std::vector<std::string> source_dirs;
  size_t checkpoint_mib = 256;
};

std::atomic<bool> interrupted{false};
extern "C" void on_interrupt(int) { interrupted = true; }

// ~/.vepro_history ($HOME's), or none when HOME is not set.
std::string history_file() {
  const char* home = std::getenv("HOME");
  return home && *home ? (std::filesystem::path(home) / ".vepro_history").string() : "";
}

// An empty line repeats the previous command (step, next), as in GDB; Ctrl-C stops a running command (a
// backstep's replay too) or, at the prompt, cancels the line; Ctrl-D ends the session.
void run_interactive(debugger::Debugger& debugger, debugger::Session& session) {
  struct sigaction action {};
  action.sa_handler = on_interrupt;  // no SA_RESTART: the prompt's read returns, so the line is cancelled
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  session.set_interrupt(&interrupted);
  debugger::LineReader reader(
      "(vdb) ", [&debugger](const std::string& line, size_t word_start) { return debugger.completions(line, word_start); },
      &interrupted, history_file());
  std::string previous;
  for (;;) {
    // Cleared before the prompt, not after it: a Ctrl-C typed just after Enter must stop the command it sent.
    interrupted = false;
    std::optional<std::string> line = reader.read();
    if (!line) break;
    std::string command = line->find_first_not_of(" \t") == std::string::npos ? previous : *line;
    previous = command;
    bool more = debugger.execute(command, std::cout);
    std::cout.flush();
    if (!more) break;
  }
  session.set_interrupt(nullptr);
}

int debug(const DebugOptions& o) {
  auto input_error = [&](const std::string& file, const std::string& what) {
    std::cerr << "vepro debug: error: " << file << ": " << what << '\n';
    return kExitInputError;
  };
  std::optional<object::Program> program = load_program("debug", o.input);
  if (!program) return kExitInputError;

  debugger::SessionOptions options;
  options.machine.kernels = o.kernels;
  options.machine.max_steps = o.max_steps;
  options.source_dirs = o.source_dirs;
  options.checkpoints.budget_bytes = o.checkpoint_mib << 20;
  if (o.checkpoint_mib == 0) {  // none: every backstep replays from the start
    options.checkpoints.interval = std::chrono::nanoseconds::max();
    options.checkpoints.instructions = UINT64_MAX;
  }
  options.source_dirs.push_back(std::filesystem::path(o.input).parent_path().string());
  try {
    if (!o.safe_z.empty()) options.machine.safe_z_register = safe_z_register(o.safe_z, *program);
  } catch (const std::invalid_argument& e) {
    std::cerr << "vepro debug: error: " << e.what() << '\n';
    return kExitUsage;
  }
  std::optional<debugger::Session> session;
  try {
    session.emplace(std::move(*program), options);
  } catch (const std::invalid_argument& e) {
    return input_error(o.input, e.what());
  }
  std::ifstream script;
  if (!o.script.empty()) {
    std::string why = unreadable_reason(o.script);
    if (why.empty()) script.open(o.script);
    if (why.empty() && !script) why = errno_text();
    if (!why.empty()) return input_error(o.script, "cannot open the script: " + why);
  }
  debugger::Debugger debugger(*session);
  std::cout << debugger::banner(*session);
  if (script.is_open()) {
    debugger.run_script(script, std::cout);
  } else if (isatty(STDIN_FILENO) == 0) {
    debugger.run_script(std::cin, std::cout);
  } else {
    run_interactive(debugger, *session);
    return kExitOk;
  }
  // A script runs to its end whatever fails; automation still learns that some command was refused.
  return debugger.errors() == 0 ? kExitOk : kExitInputError;
}

RegisterCommand reg{45, [](CLI::App& app, int& rc) {
  static DebugOptions options;
  auto* sub = app.add_subcommand("debug", "Step through a VEPRO object file (.vbin): breakpoints, watches, backstep, views");
  add_input(*sub, "program", options.input, "object file")->required();
  add_input(*sub, "--script", options.script, "run the commands of FILE (as does a non-terminal stdin), echoing each");
  add_number(*sub, "--kernels", options.kernels, "kernels of the machine, the master included", whole(1, 16));
  add_number(*sub, "--max-steps", options.max_steps, "instruction limit per kernel (0: none)", ranges::max_steps());
  sub->add_option("--safe-z", options.safe_z, "register (number or DEF name) holding the absolute Z of rapid moves");
  add_number(*sub, "--checkpoint-memory", options.checkpoint_mib,
             "MiB the backstep checkpoints may hold (0: none, every backstep replays from the start)", whole(0, 1 << 20, "MiB"));
  sub->add_option("--source-dir", options.source_dirs, "where to look for the source files (after the path the line table holds, before the .vbin's folder)");
  sub->callback(guarded("debug", options.input, rc, [] { return debug(options); }));
}};

}  // namespace
}  // namespace vepro::cli
