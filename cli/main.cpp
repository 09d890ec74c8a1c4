// The `vepro` command: one binary, one subcommand per tool (asm, disasm, run, debug, dy10, offset, ...).
#include "command.h"

#include "amobs/keep_memory.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <exception>
#include <iostream>

namespace vepro::cli {
std::vector<Command>& command_registry() {
  static std::vector<Command> registry;
  return registry;
}
}  // namespace vepro::cli

int main(int argc, char** argv) {
  using namespace vepro::cli;
  vepro::amobs::keep_freed_memory();  // GCOs and offsets reuse their working memory (amobs/keep_memory.h)
  CLI::App app{"vepro: VEPRO motion-command toolchain (assembler, VM, ΔY10 codec, AMOBS offsets)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "vepro 0.1.0");
  int exit_code = kExitOk;

  auto commands = command_registry();
  std::sort(commands.begin(), commands.end(), [](const Command& a, const Command& b) { return a.order < b.order; });
  for (const Command& c : commands) c.add(app, exit_code);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "vepro: internal error: " << e.what() << '\n';
    return kExitInternal;
  }
  return exit_code;
}
