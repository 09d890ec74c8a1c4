// SVG import: read the document, build the material region in millimetres, scale it, resample every contour at
// constant arc length, round to counts and let Clipper remove what rounding may have made overlap or cross.
#include "svg_import.h"

#include "polyline.h"
#include "region_union.h"

#include <polyclipping/clipper.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace vepro::drawing {
namespace {

namespace cl = ClipperLib;

// Curves are flattened this close to the truth, in counts: 1/64 of the step (a coarse step cuts chords of that
// order anyway), at least 1/8 and at most 1/2 count (samples stay within half a count of the true curve).
constexpr double kToleranceCounts = 1.0 / 8, kMaxToleranceCounts = 0.5;
constexpr double kTolerancePerStep = 1.0 / 64;
constexpr double kMaxCount = std::numeric_limits<std::int32_t>::max();

struct Box {
  double min_x = std::numeric_limits<double>::infinity(), min_y = min_x;
  double max_x = -min_x, max_y = -min_x;
  void add(Vec2 p) {
    min_x = std::min(min_x, p.x), max_x = std::max(max_x, p.x);
    min_y = std::min(min_y, p.y), max_y = std::max(max_y, p.y);
  }
  bool empty() const { return !(max_x >= min_x); }
  double extent() const { return empty() ? 0 : std::max(max_x - min_x, max_y - min_y); }
};

// Bounds every point a shape (and its stroke) can reach, in drawing mm, before anything is flattened.
Box control_box(const SvgDrawing& drawing, Strokes strokes) {
  Box box;
  for (const Shape& shape : drawing.shapes) {
    const double pad = shape.paint.stroke && strokes == Strokes::outline
                           ? shape.paint.stroke_width * std::max(1.0, shape.paint.miter_limit) * shape.to_mm.max_stretch()
                           : 0;
    const auto add = [&](Vec2 user) {
      const Vec2 p = shape.to_mm(user);
      box.add(p - Vec2{pad, pad}), box.add(p + Vec2{pad, pad});
    };
    for (const Subpath& subpath : shape.subpaths)
      for (const Segment& segment : subpath.segments) {
        if (const auto* l = std::get_if<LineSegment>(&segment)) {
          add(l->from), add(l->to);
        } else if (const auto* c = std::get_if<CubicSegment>(&segment)) {
          add(c->p0), add(c->p1), add(c->p2), add(c->p3);
        } else {
          const auto& a = std::get<ArcSegment>(segment);
          const double r = std::max(a.rx, a.ry);
          for (Vec2 corner : {Vec2{-r, -r}, Vec2{r, -r}, Vec2{r, r}, Vec2{-r, r}}) add(a.centre + corner);
        }
      }
  }
  return box;
}

void validate(const ImportOptions& o) {
  if (!(o.counts_per_mm > 0) || !(o.step_um > 0)) throw std::invalid_argument("--cpm and --step must be positive");
  if (!(o.size_mm >= 0) || !(o.scale >= 0)) throw std::invalid_argument("--size and --scale must be positive");
  if (o.size_mm > 0 && o.scale > 0) throw std::invalid_argument("--size and --scale exclude each other");
  if (o.size_mm * o.counts_per_mm > kMaxCount)
    throw std::invalid_argument("--size times --cpm exceeds the 32-bit count range");
  if (o.step_um / 1000 * o.counts_per_mm < 1)
    throw std::invalid_argument("--step is smaller than one count: consecutive samples would coincide");
}

void warn(const ImportOptions& o, SourcePosition where, const std::string& message) {
  if (o.warn) o.warn({where, message});
}

const char* strokes_note(Strokes s) {
  switch (s) {
    case Strokes::ignore: return "ignored (--strokes ignore)";
    case Strokes::outline: return "imported as outlines at their stroke-width, joins and caps (--strokes outline)";
    case Strokes::centerline: return "imported as centrelines, open sets after the region (--strokes centerline)";
  }
  return "";
}

// Samples every `step` counts along a closed or open line already in counts; empty when it is too short.
std::vector<CountPoint> sample(Polyline line, bool closed, double step, std::size_t& budget, const ImportOptions& o,
                               SourcePosition where) {
  if (closed && (line.front().x != line.back().x || line.front().y != line.back().y)) line.push_back(line.front());
  const double total = length(line);
  if (!(total / step < static_cast<double>(budget))) {
    throw SvgError(where, "sampling would exceed " + std::to_string(o.max_points) + " points: increase --step");
  }
  const std::size_t count = point_count_for_step(total, step, closed);
  if (count < (closed ? 3u : 2u) || !(total > 0)) return {};
  if (closed) {  // a sliver narrower than a step (mean width 2 area / length) cannot be sampled without crossing
    double twice_area = 0;
    for (std::size_t i = 1; i < line.size(); ++i) twice_area += line[i - 1].x * line[i].y - line[i].x * line[i - 1].y;
    if (std::fabs(twice_area) / total < step) return {};
  }
  if (count > budget) throw SvgError(where, "sampling would exceed " + std::to_string(o.max_points) + " points: increase --step");
  budget -= count;
  std::vector<CountPoint> out;
  out.reserve(count);
  for (Vec2 p : resample(line, count, closed))
    out.push_back({static_cast<std::int32_t>(std::lround(p.x)), static_cast<std::int32_t>(std::lround(p.y))});
  return out;
}

std::vector<CountPoint> set_of(const cl::Path& path) {
  std::vector<CountPoint> out;
  out.reserve(path.size());
  for (const cl::IntPoint& p : path) out.push_back({static_cast<std::int32_t>(p.X), static_cast<std::int32_t>(p.Y)});
  return out;
}

// Rounding to counts may let neighbouring contours overlap or a thin part cross itself: the union of the rounded
// contours (collinear samples kept) is the region as the counts describe it. Clipper's strictly-simple mode
// would also split contours that touch at a point, but it is quadratic in a contour's length (35 s on one icon).
std::vector<BaseSet> untangle(const std::vector<std::vector<CountPoint>>& contours) {
  cl::Paths paths;
  for (const auto& c : contours) {
    cl::Path path;
    for (const CountPoint& p : c) path.push_back({p.x, p.y});
    paths.push_back(std::move(path));
  }
  std::vector<BaseSet> sets;
  for (const cl::Path& path : union_nonzero(paths, true, 2)) sets.push_back({set_of(path), true});
  return sets;
}

}  // namespace

std::vector<BaseSet> import_svg(std::string_view svg, const ImportOptions& options) {
  validate(options);
  const SvgDrawing drawing = read_drawing(svg, options.warn);
  const Box control = control_box(drawing, options.strokes);
  if (drawing.shapes.empty() || !(control.extent() > 0))
    throw SvgError(drawing.root, "the drawing paints nothing: no visible filled or stroked shape with an extent");

  // The scale is known before flattening except with --size, where the control box (never smaller than the
  // region) gives a scale at most the final one: the tolerance in counts only shrinks.
  const double cpm = options.counts_per_mm;
  const double scale = options.size_mm > 0 ? options.size_mm / control.extent() : options.scale > 0 ? options.scale : 1;
  if (options.size_mm == 0) {
    const double reach = std::max({std::fabs(control.min_x), std::fabs(control.max_x), std::fabs(control.min_y),
                                   std::fabs(control.max_y)});
    if (reach * scale * cpm > kMaxCount)
      throw SvgError(drawing.root, "at 1:1 the drawing reaches " + std::to_string(reach * scale) +
                             " mm from its origin: beyond the 32-bit count range at --cpm (use --size or --scale)");
  }
  RegionOptions region_options;
  region_options.strokes = options.strokes;
  const double step = options.step_um / 1000 * cpm;
  region_options.tolerance_mm = std::clamp(step * kTolerancePerStep, kToleranceCounts, kMaxToleranceCounts) / (cpm * scale);
  region_options.origin = {control.min_x, control.min_y};
  const Region region = material_region(drawing, region_options);

  if (region.stroke_only > 0) {
    const auto first = std::find_if(drawing.shapes.begin(), drawing.shapes.end(),
                                    [](const Shape& s) { return s.paint.stroke && !s.paint.fill; });
    warn(options, first->where, std::to_string(region.stroke_only) + " stroke-only element" +
                                    (region.stroke_only == 1 ? " " : "s ") + strokes_note(options.strokes));
  }
  if (region.clipped) {
    std::ostringstream size;
    size << std::setprecision(6) << drawing.width_mm << " x " << drawing.height_mm << " mm";
    warn(options, drawing.root, "what lies beyond the viewport (" + size.str() + ") is clipped off, as a renderer does");
  }
  Box drawn;
  for (const Polyline& c : region.contours)
    for (Vec2 p : c) drawn.add(p);
  for (const Centerline& c : region.centerlines)
    for (Vec2 p : c.line) drawn.add(p);
  if (drawn.empty()) throw SvgError(drawing.root, "the drawing fills nothing: its shapes enclose no area (see --strokes)");

  // mm -> counts
  Affine to_counts{scale * cpm, 0, 0, scale * cpm, 0, 0};
  if (options.size_mm > 0) {
    if (!(drawn.extent() > 0)) throw SvgError(drawing.root, "the drawing has no extent");
    const double k = options.size_mm / drawn.extent() * cpm;
    to_counts = {k, 0, 0, k, -drawn.min_x * k, -drawn.min_y * k};
  }
  std::size_t budget = options.max_points;
  std::vector<std::vector<CountPoint>> contours;
  std::size_t dropped = 0;
  for (Polyline c : region.contours) {
    for (Vec2& p : c) p = to_counts(p);
    std::vector<CountPoint> points = sample(std::move(c), true, step, budget, options, drawing.root);
    if (points.empty()) ++dropped;
    else contours.push_back(std::move(points));
  }
  if (dropped > 0)
    warn(options, drawing.root, std::to_string(dropped) + " contour" + (dropped == 1 ? " is" : "s are") +
                          " shorter than three steps or narrower than one and dropped (a smaller --step keeps them)");
  std::vector<BaseSet> sets = untangle(contours);
  for (const Centerline& c : region.centerlines) {
    Polyline line = c.line;
    for (Vec2& p : line) p = to_counts(p);
    std::vector<CountPoint> points = sample(std::move(line), c.closed, step, budget, options, drawing.root);
    if (!points.empty()) sets.push_back({std::move(points), c.closed});
  }
  if (sets.empty()) throw SvgError(drawing.root, "every contour is shorter than three steps: use a smaller --step");
  return sets;
}

void write_base_csv(std::ostream& out, const std::vector<BaseSet>& sets) {
  out << "set,x,y\n";
  for (std::size_t i = 0; i < sets.size(); ++i) {
    for (const CountPoint& p : sets[i].points) out << i << ',' << p.x << ',' << p.y << '\n';
    if (sets[i].closed && !sets[i].points.empty())
      out << i << ',' << sets[i].points.front().x << ',' << sets[i].points.front().y << '\n';
  }
}

}  // namespace vepro::drawing
