// `vepro import`: SVG path drawings to AMOBS base sets in encoder counts (CSV `set,x,y`).
#pragma once

#include "svg_document.h"

#include <cstdint>
#include <iosfwd>
#include <string_view>
#include <vector>

namespace vepro::cases {

struct ImportOptions {
  double size_mm = 0;          // the drawing's larger extent after scaling
  double counts_per_mm = 0;    // encoder counts per millimetre
  double step_um = 0;          // arc-length spacing of the samples, micrometres
  std::size_t max_points = 50'000'000;  // refuse drawings that would sample to more points than this
};

struct CountPoint {
  std::int32_t x = 0, y = 0;
  bool operator==(const CountPoint&) const = default;
};

// One base set per subpath, in document order. In memory a closed subpath (Z) does not repeat its first point;
// in files it does (write_base_csv).
struct BaseSet {
  std::vector<CountPoint> points;
  bool closed = false;
};

// Scales so the larger extent of the drawing's bounding box is size_mm, puts the box's lower-left corner at
// (0,0), flips y (SVG y points down, machine y up) and samples each subpath at a constant arc-length spacing
// (step_um adjusted so the subpath holds a whole number of equal intervals), rounding to counts.
// Throws std::invalid_argument for bad options, SvgError (position in `svg`) for a bad or unusable drawing.
std::vector<BaseSet> import_svg(std::string_view svg, const ImportOptions& options);

// CSV with header `set,x,y`, one row per point, set = 0-based base-set index. A closed set ends with its first
// point again, so a set in the file is closed exactly when its last point equals its first (as GCO and
// `vepro offset` read it).
void write_base_csv(std::ostream& out, const std::vector<BaseSet>& sets);

}  // namespace vepro::cases
