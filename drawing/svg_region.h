// The material region of a drawing: the union of its filled areas and stroke outlines (Clipper, on a fine
// integer grid) inside the root viewport, as closed contours; stroke centrelines when they are asked for instead.
#pragma once

#include "polyline.h"
#include "svg_document.h"

#include <cstddef>
#include <vector>

namespace vepro::drawing {

// What becomes of a stroke: nothing, its outline (at stroke-width, joins, caps) as material, or its centreline
// as an open (or closed) set for engraving.
enum class Strokes { ignore, outline, centerline };

struct Centerline {
  Polyline line;  // a closed one ends with its first point again
  bool closed = false;
};

struct Region {
  // SvgDrawing millimetres, y up. Each outer contour (counter-clockwise) is followed by its islands (clockwise);
  // contours do not repeat their first point and do not cross or overlap each other or themselves (where the
  // region pinches to a point, two contours may share that vertex).
  std::vector<Polyline> contours;
  std::vector<Centerline> centerlines;  // Strokes::centerline only, in paint order
  std::size_t stroke_only = 0;          // elements that have a stroke and no fill
  bool clipped = false;                 // something reached beyond the root viewport and was cut off there
};

struct RegionOptions {
  Strokes strokes = Strokes::outline;
  double tolerance_mm = 1e-4;  // largest distance of the flattened curves from the true ones
  Vec2 origin;                 // a point near the drawing, so grid coordinates stay small
  std::size_t max_points = 20'000'000;  // flattened points, all shapes together
};

// Throws SvgError for a drawing too detailed for max_points or too large for the grid.
Region material_region(const SvgDrawing& drawing, const RegionOptions& options);

}  // namespace vepro::drawing
