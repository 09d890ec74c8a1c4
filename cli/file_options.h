// File options declared with their role, input or output: one rule, checked while parsing, refuses an output that
// names an input or another output (exit 2, before anything is read or written).
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace vepro::cli {

// A file the command reads ("-": standard input where the command allows it).
CLI::Option* add_input(CLI::App& sub, const std::string& names, std::string& path, const std::string& help);

// The files an output option writes for its value (a prefix writes several); by default the value itself.
using OutputFiles = std::function<std::vector<std::string>(const std::string& value)>;

// A file the command writes ("-": standard output, where the command allows it).
CLI::Option* add_output(CLI::App& sub, const std::string& names, std::string& path, const std::string& help,
                        OutputFiles files = {});

// A folder the command writes whole: no input may lie in it, and it is no name for standard output.
CLI::Option* add_output_folder(CLI::App& sub, const std::string& names, std::string& path, const std::string& help);

// Runs `check` when the subcommand's command line is parsed, before its callback (several checks run in order).
void after_parse(CLI::App& sub, std::function<void()> check);

// Lines `input CMD OPTION` and `output CMD OPTION file|folder`, for the CLI property test.
void list_file_options(std::ostream& out);

}  // namespace vepro::cli
