// Registry of `vepro` subcommands: each cmd_*.cpp registers itself, main.cpp wires them into one CLI11 app.
#pragma once

#include <CLI/CLI.hpp>

#include <exception>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

namespace vepro::cli {

// Process exit codes shared by every subcommand (documented in docs/reference/cli.md).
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

// A subcommand's callback around `body`, which returns the exit code and reports every error it expects. An
// exception escaping it is a bug in vepro: printed as `vepro <name>: error: <where>: <what>`, exit kExitInternal.
// `where` (usually the input file option) is read when the callback runs, after parsing.
template <class Body>
std::function<void()> guarded(std::string name, const std::string& where, int& exit_code, Body body) {
  return [name = std::move(name), &where, &exit_code, body] {
    try {
      exit_code = body();
    } catch (const std::exception& e) {
      std::cerr << "vepro " << name << ": error: " << where << ": " << e.what() << '\n';
      exit_code = kExitInternal;
    }
  };
}

struct RegisterCommand {
  RegisterCommand(int order, std::function<void(CLI::App&, int&)> add) {
    command_registry().push_back({order, std::move(add)});
  }
};

}  // namespace vepro::cli
