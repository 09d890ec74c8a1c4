// A first pass over an ASCII DXF's group pairs, before dxflib reads it: what dxflib would misread silently (a
// coordinate that is no number reads as 0) or could not survive (vertex counts it allocates blindly) is refused
// with its line.
#pragma once

#include "svg_document.h"

#include <string_view>

namespace vepro::drawing {

// Throws SvgError at the offending line: a group code that is no integer or no DXF group code, a code without its
// value, a numeric group whose value is no finite number, an LWPOLYLINE bulge (42) before its first vertex, a count
// of vertices, knots, control or fit points that is negative or larger than the file could hold.
void check_dxf_groups(std::string_view text);

}  // namespace vepro::drawing
