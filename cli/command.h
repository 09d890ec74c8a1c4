// Registry of `vepro` subcommands: each cmd_*.cpp registers itself, main.cpp wires them into one CLI11 app.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace vepro::cli {

// Process exit codes shared by every subcommand (documented in docs/cli.md).
enum ExitCode : int {
  kExitOk = 0,
  kExitInputError = 1,   // unreadable or invalid input: source diagnostics, corrupt image, bad CSV
  kExitUsage = 2,        // bad command line
  kExitFault = 3,        // the VM faulted (bad address, register, opcode, stack)
  kExitStepLimit = 4,    // --max-steps reached before END
  kExitDeadlock = 5,     // kernels wait on each other forever
  kExitInternal = 70,    // a bug in vepro: please report
};

// A subcommand adds itself to `app` and returns the exit code from its callback through `exit_code`.
struct Command {
  int order;  // position in `vepro --help`
  std::function<void(CLI::App& app, int& exit_code)> add;
};

std::vector<Command>& command_registry();

struct RegisterCommand {
  RegisterCommand(int order, std::function<void(CLI::App&, int&)> add) {
    command_registry().push_back({order, std::move(add)});
  }
};

}  // namespace vepro::cli
