// Fuzzes import_svg: any bytes must give base sets or a clean SvgError, never a crash, hang or runaway memory.
#include "cases/svg_import.h"

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  // A modest point budget keeps every run fast; the limit itself is part of what is tested.
  const vepro::cases::ImportOptions options{100, 1000, 50, 200000};
  try {
    for (const auto& set : vepro::cases::import_svg(text, options))
      if (set.points.empty()) __builtin_trap();  // every imported set holds at least one sample
  } catch (const vepro::cases::SvgError&) {
  }
  return 0;
}
