// The man page and the bash and zsh completions, generated from the command table CLI11 holds (the installed files).
#pragma once

#include <CLI/CLI.hpp>

#include <ostream>
#include <string>

namespace vepro::cli {

// vepro(1) in roff: every subcommand with its description, positional inputs and options (names, value type,
// help text as `--help` gives it), the exit codes, where the docs are installed.
void write_man_page(const CLI::App& app, std::ostream& out);

// A bash completion script (`complete -F _vepro vepro`): subcommands after `vepro` (and after `vepro dy10`),
// each command's options after a `-`, the choices of a choice option (--post linuxcnc|grbl|...), else file names.
void write_bash_completion(const CLI::App& app, std::ostream& out);

// A zsh completion function (#compdef vepro) with the same table, options described by their help's first clause.
void write_zsh_completion(const CLI::App& app, std::ostream& out);

// "vepro 0.1.0 (commit 0123456789ab)": the project version and the git commit the binary was built from.
std::string version_text();

}  // namespace vepro::cli
