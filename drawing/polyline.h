// Polylines: flattening path segments within a tolerance and resampling at constant arc-length spacing.
#pragma once

#include "svg_path.h"

#include <cstddef>
#include <vector>

namespace vepro::drawing {

using Polyline = std::vector<Vec2>;

// The subpath as a polyline whose chords deviate from the true curve by at most `tolerance`.
Polyline flatten(const Subpath& subpath, double tolerance);

double length(const Polyline& line);

// `count` points spread at equal arc-length spacing along `line`. An open line keeps both ends (count >= 2);
// a closed line (last point == first) does not repeat its first point, the spacing wraps around instead.
Polyline resample(const Polyline& line, std::size_t count, bool closed);

// Number of points resample() needs for a spacing as close as possible to `step` (the spacing becomes
// length / intervals, so the last interval is as long as the others).
std::size_t point_count_for_step(double length, double step, bool closed);

}  // namespace vepro::drawing
