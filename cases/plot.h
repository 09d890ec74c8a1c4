// Plots of setpoint streams: top (XY), isometric and front (XZ) views, cutting red, rapid blue, as SVG and PNG.
#pragma once

#include "png.h"
#include "stream_csv.h"
#include "svg_path.h"

#include <string>
#include <vector>

namespace vepro::cases {

enum class View { kTop, kIsometric, kFront };
const char* view_name(View view);  // "top", "iso", "front"

struct PlotOptions {
  int width = 1200, height = 900;     // pixels (the SVG uses the same user units)
  int margin = 20;                    // pixels around the drawing
  std::size_t max_segments = 400000;  // drawn segments per view, whatever the stream length
};

// A polyline in pixel coordinates (y down), one colour.
struct Stroke {
  std::vector<Vec2> points;
  bool rapid = false;
};

struct Picture {
  View view;
  int width, height;
  std::vector<Stroke> strokes;
  std::size_t segments() const;
};

// Projects (top: x,y; front: x,z seen from -y; isometric: seen from (1,-1,1)), fits the drawing into the image
// keeping its aspect ratio, and decimates: a point closer than a tolerance (from 0.5 px, doubled until the
// picture has at most max_segments segments) to the last kept point of its stroke is dropped; stroke ends and
// every change between cutting and rapid are kept.
Picture project(const std::vector<StreamPoint>& stream, View view, const PlotOptions& options = {});

std::string to_svg(const Picture& picture);

// One-pixel lines (Bresenham), strokes drawn in stream order on white.
Image rasterize(const Picture& picture);

constexpr Rgb kCutColour{255, 0, 0};
constexpr Rgb kRapidColour{0, 0, 255};

}  // namespace vepro::cases
