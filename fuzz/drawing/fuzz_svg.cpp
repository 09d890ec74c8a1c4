// Fuzzes import_svg: any bytes must give base sets or a clean SvgError, never a crash, hang or runaway memory.
#include "drawing/svg_import.h"

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  // The first byte picks the frame (--size or 1:1) and the stroke mode; the rest is the document.
  const std::uint8_t mode = data[0];
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  // A modest point budget keeps every run fast; the limit itself is part of what is tested.
  vepro::drawing::ImportOptions options{(mode & 1) ? 0.0 : 100.0, 1000, 50, 200000};
  options.strokes = static_cast<vepro::drawing::Strokes>((mode >> 1) % 3);
  options.warn = [](const vepro::drawing::SvgWarning& w) {
    if (w.message.empty() || w.where.line == 0) __builtin_trap();
  };
  try {
    for (const auto& set : vepro::drawing::import_svg(text, options))
      if (set.points.size() < (set.closed ? 3u : 2u)) __builtin_trap();  // closed sets enclose, open ones span
  } catch (const vepro::drawing::SvgError& e) {
    if (e.where.line == 0) __builtin_trap();
  }
  return 0;
}
