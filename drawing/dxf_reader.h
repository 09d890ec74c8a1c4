// A DXF drawing read with dxflib (QCAD's reader) into flat pieces in millimetres: every visible LINE, ARC,
// CIRCLE, ELLIPSE, LWPOLYLINE/POLYLINE and SPLINE of model space, blocks expanded through their INSERTs.
#pragma once

#include "polyline.h"
#include "svg_document.h"

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace vepro::drawing {

// Which entity of the file a piece comes from, for messages: "ARC 2F on layer CUT" and its line.
struct DxfSource {
  std::string entity;  // LINE, ARC, ...
  std::string handle;  // hexadecimal as in the file; empty when the file gives none (R12)
  std::string layer;
  std::string block;        // the block the entity is defined in; empty in model space
  SourcePosition where;     // the entity's line (column 1); line 1 when the file gives no handle
  std::string describe() const;  // "ARC 2F on layer CUT (in block BOLT)"
};

struct DxfPiece {
  Polyline line;        // world coordinates, millimetres, y up; a closed piece does not repeat its first point
  bool closed = false;  // CIRCLE, full ELLIPSE, closed polyline or spline
  DxfSource source;
};

struct DxfDrawing {
  std::vector<DxfPiece> pieces;  // in file order, INSERTs expanded where they stand
  double mm_per_unit = 1;        // from $INSUNITS
  SourcePosition root;           // the first line, for messages about the whole drawing
};

struct DxfReadOptions {
  double tolerance_mm = 1e-4;  // largest distance of a flattened curve from the true one, in world millimetres
  std::size_t max_points = 20'000'000;  // flattened points, all pieces together
  WarningSink warn;
};

// Refuses with SvgError (at the entity's line where it has one): text that dxflib cannot read as ASCII DXF, a
// $INSUNITS that is not a length a part is drawn in, an INSERT of a missing block or one that contains itself,
// a SPLINE without control points and knots or with inconsistent ones, a drawing that flattens to too many points.
// Warns about what it skips: entities on frozen or off layers, in paper space, or not in the XY plane, and kinds
// that are no outline (TEXT, HATCH, DIMENSION, POINT, ...), and about a unitless drawing (read as millimetres).
DxfDrawing read_dxf(std::string_view text, const DxfReadOptions& options);

}  // namespace vepro::drawing
