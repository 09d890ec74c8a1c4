// `vepro import`: an SVG drawing's material region (what a browser fills) to AMOBS base sets in encoder counts
// (CSV `set,x,y`).
#pragma once

#include "svg_document.h"
#include "svg_region.h"

#include <cstdint>
#include <iosfwd>
#include <string_view>
#include <vector>

namespace vepro::drawing {

struct ImportOptions {
  double size_mm = 0;          // the region's larger extent after scaling; 0: 1:1 (times `scale`)
  double counts_per_mm = 1000;  // encoder counts per millimetre (1 count = 1 µm, as the jobs use)
  double step_um = 100;         // arc-length spacing of the samples, micrometres (the jobs' default)
  std::size_t max_points = 50'000'000;  // refuse drawings that would sample to more points than this
  double scale = 0;            // with size_mm 0: the drawing's physical size times this (0 means 1)
  Strokes strokes = Strokes::outline;
  WarningSink warn = {};       // what was ignored, and what was done with strokes; nothing is reported when empty
};

struct CountPoint {
  std::int32_t x = 0, y = 0;
  bool operator==(const CountPoint&) const = default;
};

// In memory a closed set does not repeat its first point; in files it does (write_base_csv).
struct BaseSet {
  std::vector<CountPoint> points;
  bool closed = false;
};

// The base sets of the drawing's material region (svg_region.h): closed, each outer contour counter-clockwise
// and followed by its islands (clockwise), in the machine frame (y up), without overlaps or self-crossings;
// then, with Strokes::centerline, one open or closed set per stroked subpath in paint order.
// Frame: 1:1 (size_mm 0) keeps the drawing's millimetres with the origin at the viewport's bottom-left
// corner (times `scale`); size_mm scales the region's bounding box uniformly so its larger side is size_mm and
// puts its lower-left corner at (0,0). Each contour is sampled at a constant arc-length spacing (step_um
// adjusted to a whole number of equal intervals) and rounded to counts; a contour shorter than three steps or
// narrower than one (mean width 2 area / length) is dropped with a warning.
// Throws std::invalid_argument for bad options, SvgError (position in `svg`) for a bad or unusable drawing.
std::vector<BaseSet> import_svg(std::string_view svg, const ImportOptions& options);

// CSV with header `set,x,y`, one row per point, set = 0-based base-set index. A closed set ends with its first
// point again, so a set in the file is closed exactly when its last point equals its first (as GCO and
// `vepro offset` read it).
void write_base_csv(std::ostream& out, const std::vector<BaseSet>& sets);

}  // namespace vepro::drawing
