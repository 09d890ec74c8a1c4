// `vepro view`: one self-contained HTML page (three.js bundled in at build time) that shows a setpoint stream in
// 3D, with a tool marker moved along the setpoint index, toggles per level and the base curves.
#pragma once

#include "stream_csv.h"

#include <array>
#include <ostream>
#include <string>
#include <vector>

namespace vepro::output {

struct ViewerOptions {
  std::string title;
  double counts_per_mm = 1000;
  std::size_t max_vertices = 250000;  // drawn points; the figures and the readout's index cover the whole stream
  std::vector<std::vector<std::array<double, 3>>> base;     // base curves to draw (the part outline), counts
  std::vector<std::vector<std::array<double, 3>>> not_cut;  // outlines no tool could enter, counts
};

// The points kept for display: every change of move kind and of run, the first and the last setpoint, and in
// between a point when it lies at least `tolerance` counts (3D) from the last kept one; the tolerance is 0 when
// the stream fits max_vertices, else doubled from 1/20000 of the bounding box diagonal until it fits.
struct Decimated {
  std::vector<std::size_t> kept;  // setpoint indices, ascending
  double tolerance = 0;
};
Decimated decimate_for_display(const std::vector<StreamPoint>& stream, std::size_t max_vertices);

// Writes the page. Throws std::invalid_argument when the stream has fewer than two setpoints.
void write_viewer(std::ostream& out, const std::vector<StreamPoint>& stream, const ViewerOptions& options);

// Base curves from a base.csv (set,x,<second axis>): XY curves at z, or XZ curves (second axis z) at y = 0.
std::vector<std::vector<std::array<double, 3>>> read_base_curves(std::istream& in, double z);

}  // namespace vepro::output
