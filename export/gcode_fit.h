// Fitting a run of feed setpoints with few G-code moves: straight lines (G1) and XY arcs (G2/G3, helical with Z).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace vepro::output {

using CountPoint3 = std::array<std::int64_t, 3>;  // x, y, z in counts

// One G-code move of a fitted run: from the end of the move before (or the run's first point) to points[end].
// An arc turns about `center` (counts, on the G-code's resolution) in the XY plane, Z linear in its angle.
struct FittedMove {
  std::size_t end = 0;
  bool arc = false;
  bool clockwise = false;            // G2 (else G3); arcs only
  std::array<std::int64_t, 2> center{};  // x, y; arcs only
};

// Covers points[0] -> points[1] -> ... -> points.back() (consecutive points differ) with as few moves as a
// greedy search finds, each ending on a point of the run and keeping every point it passes within `tolerance`
// counts of the move as LinuxCNC interprets it: a line within tolerance of its chord, in the run's order (no
// point behind the one before it); an arc with its rounded centre, its radius interpolated from start to end (as
// LinuxCNC spirals a mismatched end) and Z linear in the angle, turning one way by at most one full circle, with
// no point's angle behind the one before it and the arc between two points within tolerance of their chord. A
// full circle ends exactly where it starts. With has_z false, Z is ignored. Tolerance 0 gives one line per
// point. Throws std::invalid_argument for a negative or non-finite tolerance.
std::vector<FittedMove> fit_moves(std::span<const CountPoint3> points, double tolerance, bool has_z);

}  // namespace vepro::output
