// Test helpers for comparing an import with a renderer: rsvg-convert's alpha mask of an SVG, a rasterizer for
// imported base sets in the same pixel frame, and intersection-over-union of two masks.
#pragma once

#include "drawing/svg_import.h"

#include <string>
#include <vector>

namespace vepro::drawing::test {

struct Mask {
  int width = 0, height = 0;
  std::vector<float> coverage;  // 0..1, row-major, top row first
  bool inside(std::size_t i) const;
};

// A pixel counts as drawn when at least a quarter of it is covered (rsvg alpha >= 64): half-transparent
// paint is still material to the importer.
constexpr double kCoverage = 0.25;
// Two anti-aliasing rasterizers differ by a few per cent in an edge pixel's coverage, so a straight edge that
// happens to lie near the threshold would flip a whole row of pixels: a pixel the masks disagree on is left
// out when their coverages differ by at most this.
constexpr double kCoverageAgreement = 0.1;

// Renders `svg_file` with rsvg-convert at width x height pixels (the whole viewport, stretched to that size);
// throws std::runtime_error when rsvg-convert fails.
Mask render_with_rsvg(const std::string& svg_file, int width, int height, const std::string& scratch_png);

// The closed base sets filled (even-odd: they do not overlap) in the frame of import_svg's 1:1 output for a
// viewport of width_mm x height_mm, 8 x 8 samples per pixel.
Mask rasterize(const std::vector<drawing::BaseSet>& sets, double counts_per_mm, double width_mm, double height_mm, int width,
               int height);

// |A and B| / |A or B| over the pixels drawn in A or B, leaving out disagreements within kCoverageAgreement.
double intersection_over_union(const Mask& a, const Mask& b);

}  // namespace vepro::drawing::test
