// libFuzzer target: the .vbin reader refuses or accepts any bytes without crashing; accepted files write back identically.
#include "assembler/disassembler.h"
#include "object/vbin.h"

#include <cstdint>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace vepro;
  const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(data), size);
  auto program = object::read(bytes);
  if (!program) {
    if (program.error().offset > size || program.error().reason.empty()) std::abort();  // unlocated refusal
    return 0;
  }
  const auto written = object::write(*program);
  if (written.size() != size || !std::equal(written.begin(), written.end(), bytes.begin())) std::abort();  // not canonical
  (void)assembler::disassemble(*program);
  return 0;
}
