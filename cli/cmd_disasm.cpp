// `vepro disasm`: prints a .vbin object file as source that reassembles to the identical file.
#include "command.h"
#include "file_error.h"
#include "file_options.h"
#include "output_file.h"
#include "program_file.h"

#include "assembler/assembler.h"
#include "assembler/disassembler.h"
#include "object/vbin.h"

#include <cstdio>
#include <iostream>

namespace vepro::cli {
namespace {

struct DisasmOptions {
  std::string input;
  std::string output;
};

int run(const DisasmOptions& o) {
  std::optional<object::Program> program = load_program("disasm", o.input);
  if (!program) return kExitInputError;
  const std::string text = assembler::disassemble(*program);
  if (o.output.empty() || is_stdout(o.output)) {
    std::cout << text;
    return std::cout.flush() ? kExitOk : kExitInputError;
  }
  std::FILE* f = std::fopen(o.output.c_str(), "wb");
  const bool ok = f && std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if (!f || std::fclose(f) != 0 || !ok) {
    std::cerr << "vepro disasm: error: " << o.output << ": cannot write the source: " << errno_text() << '\n';
    return kExitInputError;
  }
  return kExitOk;
}

RegisterCommand reg{20, [](CLI::App& app, int& rc) {
  static DisasmOptions options;
  auto* sub = app.add_subcommand("disasm", "Disassemble an object file (.vbin) into source that reassembles identically");
  add_input(*sub, "object", options.input, "object file")->required();
  add_output(*sub, "-o,--output", options.output, "source file to write (default, or -: standard output)");
  sub->callback(guarded("disasm", options.input, rc, [] { return run(options); }));
}};

}  // namespace
}  // namespace vepro::cli
