// Loose DXF entities joined end to end into outlines: pieces whose ends meet within a tolerance become one
// polyline, closed where it comes back to its start.
#pragma once

#include "dxf_reader.h"

#include <vector>

namespace vepro::drawing {

struct DxfChain {
  Polyline line;  // a closed chain does not repeat its first point
  bool closed = false;
  std::vector<DxfSource> sources;  // the entities along it, in order
};

// Closed pieces stay as they are; open ones are joined greedily, each end to the nearest free end within
// `tolerance` (millimetres), the gap closed by moving the joined end onto the other. Chains come in the order of
// their first piece.
std::vector<DxfChain> chain_pieces(std::vector<DxfPiece> pieces, double tolerance);

}  // namespace vepro::drawing
