// libFuzzer target: any source text must assemble or get located diagnostics, and what assembles must round-trip.
#include "assembler/assembler.h"
#include "assembler/disassembler.h"
#include "object/vbin.h"

#include <cstdint>
#include <cstdlib>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace vepro;
  assembler::Options options;
  // Included and data files read as empty: the fuzzer explores the source, not the file system.
  options.read_file = [](const std::string&) -> std::optional<std::string> { return std::nullopt; };
  options.listing = true;
  const assembler::Result r = assembler::assemble(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.vasm", options);
  if (!r.ok()) {
    if (r.error_count() == 0) std::abort();  // no program and no reason why
    for (const assembler::Diagnostic& d : r.diagnostics) (void)assembler::format(d);
    return 0;
  }
  const auto bytes = object::write(*r.program);
  auto back = object::read(bytes);
  if (!back || !(*back == *r.program)) std::abort();  // the assembler produced an object file its own reader refuses
  const assembler::Result again = assembler::assemble(assembler::disassemble(*back), "disassembly.vasm", options);
  if (!again.ok() || object::write(*again.program) != bytes) std::abort();  // disassembly did not reassemble identically
  return 0;
}
