// The `vepro` command: one binary, one subcommand per tool (asm, disasm, run, debug, dy10, offset, ...).
#include "command.h"
#include "file_options.h"
#include "manual.h"
#include "number_option.h"

#include "amobs/keep_memory.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <exception>
#include <iostream>
#include <string>

namespace vepro::cli {
std::vector<Command>& command_registry() {
  static std::vector<Command> registry;
  return registry;
}

namespace {

// CLI11's own parse errors ("--depth is required", "The following arguments were not expected: x") in the form of
// every other error: `vepro <cmd>: error: ...`, with where the options are listed.
std::string usage_error(const CLI::App& app, const CLI::ParseError& e) {
  std::string path;
  for (const CLI::App* sub = &app;;) {
    const auto parsed = sub->get_subcommands();
    if (parsed.empty()) break;
    sub = parsed.front();
    path += (path.empty() ? "" : " ") + sub->get_name();
  }
  const std::string where = path.empty() ? "vepro" : "vepro " + path;
  return where + ": error: " + e.what() + " (" + where + " --help lists the options)";
}

}  // namespace
}  // namespace vepro::cli

int main(int argc, char** argv) {
  using namespace vepro::cli;
  vepro::amobs::keep_freed_memory();  // GCOs and offsets reuse their working memory (amobs/keep_memory.h)
  CLI::App app{"vepro: VEPRO motion-command toolchain (assembler, VM, ΔY10 codec, AMOBS offsets)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", version_text());
  int exit_code = kExitOk;

  auto commands = command_registry();
  std::sort(commands.begin(), commands.end(), [](const Command& a, const Command& b) { return a.order < b.order; });
  for (const Command& c : commands) c.add(app, exit_code);

  if (argc == 2 && std::string(argv[1]) == "--list-numeric-options") {  // hidden: for the CLI property test
    list_numeric_options(app, std::cout);
    list_file_options(std::cout);
    return kExitOk;
  }
  // Hidden: the installed man page and completions are written by the build from this same table (cli/manual.h).
  if (argc == 2 && std::string(argv[1]) == "--man") {
    write_man_page(app, std::cout);
    return kExitOk;
  }
  if (argc == 3 && std::string(argv[1]) == "--completion") {
    const std::string shell = argv[2];
    if (shell == "bash") write_bash_completion(app, std::cout);
    else if (shell == "zsh") write_zsh_completion(app, std::cout);
    else {
      std::cerr << "vepro: error: --completion " << shell << ": expected bash or zsh\n";
      return kExitUsage;
    }
    return kExitOk;
  }
  // CLI11 would take an unknown first word, or an unknown option before any, for a missing subcommand.
  if (argc == 1) {
    std::cerr << "vepro: error: no subcommand given (vepro --help lists them)\n";
    return kExitUsage;
  }
  if (argc > 1) {
    const std::string word = argv[1];
    if (word[0] != '-') {
      auto subs = app.get_subcommands([&word](CLI::App* sub) { return sub->get_name() == word; });
      if (subs.empty()) {
        std::cerr << "vepro: error: unknown subcommand '" << word << "' (vepro --help lists them)\n";
        return kExitUsage;
      }
    } else if (word != "-h" && word != "--help" && word != "--version") {
      std::cerr << "vepro: error: unknown option '" << word << "' (vepro --help lists the subcommands, vepro --version prints the version)\n";
      return kExitUsage;
    }
  }

  try {
    app.parse(argc, argv);
  } catch (const OptionValueError& e) {
    std::cerr << e.what() << '\n';
    return kExitUsage;
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::cerr << usage_error(app, e) << '\n';
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "vepro: internal error: " << e.what() << '\n';
    return kExitInternal;
  }
  return exit_code;
}
