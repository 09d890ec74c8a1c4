// `vepro asm`: assembles a .vasm source into a .vbin object file, optionally with a listing.
#include "command.h"
#include "file_error.h"
#include "file_options.h"
#include "output_file.h"

#include "assembler/assembler.h"
#include "object/vbin.h"

#include <cstdio>
#include <iostream>

namespace vepro::cli {
namespace {

struct AsmOptions {
  std::string input;
  std::string output;
  std::string listing;
  std::vector<std::string> include_dirs;
};

// `path` "-" is standard output.
bool write_file(const std::string& path, const void* data, size_t size) {
  if (is_stdout(path)) {
    std::cout.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
    return static_cast<bool>(std::cout.flush());
  }
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  const bool ok = std::fwrite(data, 1, size, f) == size;
  return std::fclose(f) == 0 && ok;
}

std::string default_output(const std::string& input) {
  const size_t dot = input.rfind('.');
  const size_t slash = input.rfind('/');
  const bool has_extension = dot != std::string::npos && (slash == std::string::npos || dot > slash);
  return (has_extension ? input.substr(0, dot) : input) + ".vbin";
}

int run(const AsmOptions& o) {
  const std::string output = o.output.empty() ? default_output(o.input) : o.output;
  // -o and -l were checked against the source and each other while parsing; the default -o only here.
  if (o.output.empty()) {
    if (!output_spares_inputs("asm", "-o", output, {&o.input})) return kExitUsage;
    if (!o.listing.empty() && !is_stdout(o.listing) && same_file(o.listing, output)) {
      std::cerr << "vepro asm: error: -l " << o.listing << ": and the default -o " << output << " name the same file\n";
      return kExitUsage;
    }
  }
  assembler::Options options;
  options.include_dirs = o.include_dirs;
  options.listing = !o.listing.empty();
  const assembler::Result result = assembler::assemble_file(o.input, options);
  for (const assembler::Diagnostic& d : result.diagnostics) std::cerr << assembler::format(d);
  if (!result.ok()) {
    const size_t errors = result.error_count();
    std::cerr << "vepro asm: error: " << o.input << ": " << errors << (errors == 1 ? " error" : " errors") << ", no output written\n";
    return kExitInputError;
  }
  const std::vector<std::byte> bytes = object::write(*result.program);
  if (!write_file(output, bytes.data(), bytes.size())) {
    std::cerr << "vepro asm: error: " << output << ": cannot write the object file: " << errno_text() << '\n';
    return kExitInputError;
  }
  if (!o.listing.empty() && !write_file(o.listing, result.listing.data(), result.listing.size())) {
    std::cerr << "vepro asm: error: " << o.listing << ": cannot write the listing: " << errno_text() << '\n';
    return kExitInputError;
  }
  return kExitOk;
}

RegisterCommand reg{10, [](CLI::App& app, int& rc) {
  static AsmOptions options;
  auto* sub = app.add_subcommand("asm", "Assemble a VEPRO source (.vasm) into an object file (.vbin)");
  add_input(*sub, "source", options.input, "source file")->required();
  add_output(*sub, "-o,--output", options.output, "object file (default: the source name with .vbin; - for standard output)");
  add_output(*sub, "-l,--listing", options.listing, "write a listing: address, encoding words, source line (- for standard output)");
  sub->add_option("-I,--include", options.include_dirs, "directory searched by INCLUDE, DATAFILE and DY10FILE");
  sub->callback(guarded("asm", options.input, rc, [] { return run(options); }));
}};

}  // namespace
}  // namespace vepro::cli
