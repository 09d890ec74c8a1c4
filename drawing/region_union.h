// The nonzero union of closed integer polygons as outer contours each followed by its islands, computed cluster
// by cluster: Clipper's sweep slows down badly when many separate shapes share its scanlines.
#pragma once

#include <polyclipping/clipper.hpp>

#include <vector>

namespace vepro::drawing {

// Outer contours (positive area) each followed by its holes (negative), then what lies inside the holes the
// same way. Clusters (paths whose bounding boxes, grown by `margin`, overlap transitively) come in the order of
// their first path. `preserve_collinear` keeps points on straight runs (samples) that Clipper would drop.
ClipperLib::Paths union_nonzero(const ClipperLib::Paths& paths, bool preserve_collinear, ClipperLib::cInt margin = 0);

}  // namespace vepro::drawing
