// Test inputs from public drawings prepared as a CAM export does: each curve flattened to chords, scaled, then
// resampled at a fine constant step and rounded to whole counts (a servo loop's samples along the chords).
#pragma once

#include "amobs/amobs.h"
#include "drawing/svg_document.h"
#include "drawing/svg_import.h"
#include "drawing/svg_path.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

namespace vepro::amobs::test {

struct Drawing {
  std::vector<Polyline> chords;   // the flattened subpaths, scaled, rounded to counts (closed)
  std::vector<Polyline> samples;  // the same resampled every `step` counts along the chords, rounded
};

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every subpath of the drawing's painted shapes (read as the importer reads them, transforms applied), closed
// (filled icons), Béziers and arcs as `chords` chords each, scaled so the larger extent is `size` counts with y up. Throws (SvgError, PathSyntaxError) where the reader refuses.
inline Drawing prepare_drawing(const std::string& svg, double size, int chords, double step) {
  std::vector<std::vector<Point>> paths;
  for (const drawing::Shape& shape : drawing::read_drawing(svg, {}).shapes)  // millimetres, y up
    for (const drawing::Subpath& sub : shape.subpaths) {
      std::vector<Point> pts;
      for (const drawing::Segment& seg : sub.segments) {
        const int n = std::holds_alternative<drawing::LineSegment>(seg) ? 1 : chords;
        for (int k = pts.empty() ? 0 : 1; k <= n; ++k) {
          const drawing::Vec2 p = shape.to_mm(drawing::point_at(seg, static_cast<double>(k) / n));
          pts.push_back({p.x, p.y});
        }
      }
      if (pts.size() >= 3) paths.push_back(std::move(pts));
    }
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  for (const auto& path : paths)
    for (Point p : path) x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
  const double scale = size / std::max(x1 - x0, y1 - y0);
  Drawing d;
  for (const auto& path : paths) {
    Polyline chord{{}, true}, sample{{}, true};
    std::vector<Point> scaled;
    for (Point p : path) scaled.push_back({(p.x - x0) * scale, (p.y - y0) * scale});
    for (Point p : scaled) chord.points.push_back({std::round(p.x), std::round(p.y)});
    // Resampled along the closed chain of chords at a constant step, from the first point.
    double next = 0, at = 0;  // arc length of the next sample, and of the current chord's start
    for (std::size_t i = 0; i < scaled.size(); ++i) {
      const Point a = scaled[i], b = scaled[(i + 1) % scaled.size()];
      const double length = std::hypot(b.x - a.x, b.y - a.y);
      for (; next < at + length; next += step) {
        const double t = (next - at) / length;
        sample.points.push_back({std::round(a.x + t * (b.x - a.x)), std::round(a.y + t * (b.y - a.y))});
      }
      at += length;
    }
    if (chord.points.size() >= 3) d.chords.push_back(std::move(chord));
    if (sample.points.size() >= 3) d.samples.push_back(std::move(sample));
  }
  return d;
}

// The drawing sampled as `vepro import` does: a constant arc-length step (µm) on the exact curves, the larger
// extent `size_mm`, rounded to whole counts; closed sets without their repeated first point.
inline std::vector<Polyline> imported(const std::string& file, double size_mm, double step_um) {
  std::vector<Polyline> out;
  for (const auto& set : drawing::import_svg(read_text(file), {size_mm, 1000, step_um})) {
    Polyline p{{}, true};
    for (const auto& q : set.points) p.points.push_back({double(q.x), double(q.y)});
    if (set.closed && p.points.size() > 1 && p.points.back().x == p.points.front().x &&
        p.points.back().y == p.points.front().y)
      p.points.pop_back();
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace vepro::amobs::test
