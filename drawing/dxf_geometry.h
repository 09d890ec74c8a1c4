// DXF curve geometry in an entity's own plane: circular arcs (ARC, CIRCLE, polyline bulges), elliptical arcs and
// NURBS (de Boor) flattened to polylines whose chords stay within a tolerance of the true curve.
#pragma once

#include "polyline.h"

#include <cstddef>
#include <string>
#include <vector>

namespace vepro::drawing::dxf {

// Points of centre + radius (cos a, sin a) for a from `start` over `sweep` (radians, counter-clockwise when
// positive), both ends included.
Polyline arc_points(Vec2 centre, double radius, double start, double sweep, double tolerance);

// Points of centre + cos(t) major + sin(t) minor for t from t0 to t1 (t1 > t0), both ends included.
Polyline ellipse_points(Vec2 centre, Vec2 major, Vec2 minor, double t0, double t1, double tolerance);

// Appends the segment from line.back() to `to` with DXF bulge b (tan of a quarter of the included angle, positive
// counter-clockwise; 0 is a straight line), without repeating line.back().
void append_bulge(Polyline& line, Vec2 to, double bulge, double tolerance);

struct Nurbs {
  unsigned degree = 3;
  std::vector<double> knots;    // control points + degree + 1 of them, non-decreasing
  std::vector<Vec2> points;     // control points
  std::vector<double> weights;  // one per control point (all 1 for a non-rational spline), positive
};

// Why the spline cannot be evaluated (empty when it can).
std::string nurbs_problem(const Nurbs& spline);

// The spline over its whole domain [knots[degree], knots[points]] sampled by de Boor's algorithm, each knot span
// subdivided until the chords stay within `tolerance` (checked at each chord's midpoint and quarter points).
// Throws std::length_error past max_points.
Polyline nurbs_points(const Nurbs& spline, double tolerance, std::size_t max_points);

}  // namespace vepro::drawing::dxf
