// SVG plots of base sets and their offset curves (for `vepro offset --plot` and docs/img/amobs/).
#pragma once

#include "amobs.h"

#include <span>
#include <string>
#include <vector>

namespace vepro::amobs {

struct OffsetFamily {
  double radius;
  std::vector<Polyline> curves;
};

// A standalone SVG document: base sets in black, outer offsets (r > 0) in blue, inner ones in red; y points up.
std::string svg_plot(std::span<const Polyline> base_sets, std::span<const OffsetFamily> offsets);

}  // namespace vepro::amobs
