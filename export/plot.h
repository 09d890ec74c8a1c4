// Plots of setpoint streams: top, front, side and isometric views with axes in mm, legend and title, drawn with
// cairo into PNG, SVG or PDF (by the file's extension).
#pragma once

#include "stream_csv.h"
#include "stream_parts.h"
#include "drawing/svg_path.h"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace vepro::output {

enum class View { kTop, kFront, kSide, kIsometric };
const char* view_name(View view);                        // "top", "front", "side", "iso"
std::optional<View> parse_view(const std::string& name);  // the same names

// Top: X right, Y up. Front: X right, Z up, seen from -Y. Side: Y right, Z up, seen from +X. Isometric: seen
// from (1,-1,1), Z up. All in mm on the view plane.
drawing::Vec2 project_mm(View view, double x, double y, double z);

struct Box {
  std::array<double, 3> min{}, max{};  // mm
};

struct PlotOptions {
  int width = 1200, height = 900;     // pixels (PNG), points (SVG, PDF)
  std::size_t max_segments = 400000;  // drawn segments per view, whatever the stream length
  double counts_per_mm = 1000;
  std::string title;                  // e.g. the case's name; the view and the figures follow it
  std::optional<Box> stock;           // drawn as a grey outline
  std::uint32_t pass = 0, level = 0;  // 1-based run and level (stream_parts.h); 0: every run, every level
  // The part's outline (the drawing's base sets) and the outlines no tool cuts (pocket_plan.h's NotCut), counts:
  // each drawn in its own colour with its legend row when given.
  std::vector<std::vector<std::array<double, 3>>> outline, not_cut;
};

// A polyline in pixel coordinates (y down) of one move kind.
struct Stroke {
  std::vector<drawing::Vec2> points;
  MoveKind kind = MoveKind::kCut;
};

struct Picture {
  View view = View::kTop;
  int width = 0, height = 0;
  double left = 0, top = 0, right = 0, bottom = 0;  // the plot area, pixels
  double px_per_mm = 1, u0 = 0, v0 = 0;            // pixel = (u0 + u·px_per_mm, v0 − v·px_per_mm) for view mm (u, v)
  std::string title, subtitle;
  std::vector<Stroke> strokes;
  std::vector<std::array<drawing::Vec2, 2>> stock_edges;  // pixels
  std::vector<std::vector<drawing::Vec2>> outline, not_cut;  // pixels
  drawing::Vec2 pixel(drawing::Vec2 mm) const { return {u0 + mm.x * px_per_mm, v0 - mm.y * px_per_mm}; }
  std::size_t segments() const;
};

// Projects the selected part of the stream, fits it into the plot area with equal scale on both axes, and
// decimates: a point closer than a tolerance (from 0.5 px, doubled until the picture has at most max_segments
// segments) to the last kept point of its stroke is dropped; stroke ends and every change of move kind are kept.
// Throws std::invalid_argument when the stream has fewer than two setpoints or the run (--pass) / level does not exist.
Picture project(const std::vector<StreamPoint>& stream, View view, const PlotOptions& options = {});

// Draws the picture (white background, grid, axes with ticks and labels in mm, stock, path, legend, title) into
// a file: .png (compressed RGB), .svg or .pdf. Throws std::runtime_error naming the file when it cannot be written
// or the extension is none of these.
void render(const Picture& picture, const std::string& path);

// The colours of the move kinds (0-255 RGB), also used by the 3D viewer, and of the outlines.
struct Colour {
  int r, g, b;
};
Colour kind_colour(MoveKind kind);
inline constexpr Colour kOutlineColour{70, 70, 70}, kNotCutColour{255, 140, 0};

}  // namespace vepro::output
