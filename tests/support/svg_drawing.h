// A drawing for planner tests: one even-odd SVG path on a 100 x 100 canvas, imported at `size_mm` (1 count = 1 µm).
#pragma once

#include "drawing/svg_import.h"

#include <string>
#include <vector>

namespace vepro::test {

inline std::vector<drawing::BaseSet> svg_drawing(const std::string& d, double size_mm) {
  const std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 100 100\"><path fill-rule=\"evenodd\" d=\"" + d + "\"/></svg>";
  drawing::ImportOptions o;
  o.size_mm = size_mm;
  o.counts_per_mm = 1000;
  o.step_um = 100;
  return drawing::import_svg(svg, o);
}

}  // namespace vepro::test
