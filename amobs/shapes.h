// Test curves of the thesis' kind (its Club and Doodle data are not public): closed, sampled uniformly in arc length.
#pragma once

#include "amobs.h"

#include <cstddef>

namespace vepro::amobs::shapes {

// Club-like closed curve, 100 x 100 mm (1 count = 1 µm): three lobes with 15 ripples, simple, with concave
// notches whose inner offsets self-intersect from r ≈ 2.5 mm on. K = 10000 gives δ ≈ 47 µm.
Polyline club(std::size_t points);

// Doodle-like closed self-intersecting curve, 100 x 60 mm: a 3:2 Lissajous figure with an 11-fold epicycle.
// K = 20000 gives δ ≈ 37 µm.
Polyline doodle(std::size_t points);

}  // namespace vepro::amobs::shapes
