// Fuzzes offset(): arbitrary small base sets (any shape, duplicates, crossings, open or closed) and radii must
// give finite points, curves at the offset distance, and never crash or hang.
#include "amobs/amobs.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

using namespace vepro::amobs;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 3) return 0;
  // Byte 0: radius in steps of 37 counts, sign included; byte 1: bit i = set i is open.
  const double radius = static_cast<std::int8_t>(data[0]) * 37.0;
  const std::uint8_t open_bits = data[1];
  std::vector<Polyline> sets(1);
  // Then 3-byte points (x, y in 0..4095 counts); a point with the top nibble 0xF starts a new set.
  for (std::size_t i = 2; i + 3 <= size && sets.size() <= 8; i += 3) {
    if ((data[i] & 0xF0) == 0xF0 && !sets.back().points.empty()) sets.emplace_back();
    const double x = ((data[i] & 0x0F) << 8 | data[i + 1]), y = data[i + 2] * 16.0;
    sets.back().points.push_back({x, y});
  }
  for (std::size_t s = 0; s < sets.size(); ++s) sets[s].closed = !(open_bits >> s & 1);
  if (sets.back().points.size() > 200) return 0;

  const std::vector<Polyline> curves = offset(sets, radius);
  const Accuracy a = accuracy(sets, curves, radius);
  for (const Polyline& c : curves) {
    for (Point p : c.points)
      if (!std::isfinite(p.x) || !std::isfinite(p.y)) std::abort();
    if (!c.points.empty() && resample(c, 7, 1.5).size() != 7) std::abort();
  }
  // Every offset point keeps its distance within the tolerance bands (docs/design/amobs.md, "Output"): at most ε of
  // interference margin and 3ε/4 of base simplification below, the simplification above.
  if (radius != 0 && a.points > 0 && (a.min < -1.76 || a.max > 0.76)) {
    std::fprintf(stderr, "e(j) out of band: min %g max %g at r = %g\n", a.min, a.max, radius);
    std::abort();
  }
  return 0;
}
