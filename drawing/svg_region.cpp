// Material region: shapes flattened within a tolerance, filled by their own fill rule, strokes offset in user
// space (so non-uniform transforms distort them as a renderer does), all unioned on an integer grid by Clipper.
#include "svg_region.h"

#include "region_union.h"

#include <polyclipping/clipper.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace vepro::drawing {
namespace {

namespace cl = ClipperLib;

// The grid is this much finer than the tolerance, so rounding to it costs a small part of the error budget.
constexpr double kGridPerTolerance = 8;
constexpr double kMaxGrid = 4e18;  // Clipper's full 64-bit range ends at 2^62

class Builder {
 public:
  Builder(const RegionOptions& options) : options_(options), unit_(options.tolerance_mm / kGridPerTolerance) {}

  Region build(const SvgDrawing& drawing) {
    Region region;
    for (const Shape& shape : drawing.shapes) {
      const bool stroke = shape.paint.stroke && options_.strokes != Strokes::ignore;
      if (shape.paint.stroke && !shape.paint.fill) ++region.stroke_only;
      if (shape.paint.fill) fill(shape);
      if (stroke && options_.strokes == Strokes::outline) stroke_outline(shape);
      if (stroke && options_.strokes == Strokes::centerline) centerlines(shape, region.centerlines);
    }
    cl::Paths material = union_nonzero(material_, false);
    if (drawing.width_mm > 0 && drawing.height_mm > 0) region.clipped = clip_to_viewport(drawing, material, region.centerlines);
    for (const cl::Path& path : material) region.contours.push_back(contour(path));
    return region;
  }

 private:
  [[noreturn]] static void too_large(const Shape& shape) {
    throw SvgError(shape.where, "<" + shape.element + "> lies too far from the rest of the drawing for its resolution");
  }

  cl::IntPoint grid(Vec2 mm, const Shape& shape) const {
    const double x = (mm.x - options_.origin.x) / unit_, y = (mm.y - options_.origin.y) / unit_;
    if (!(std::fabs(x) < kMaxGrid) || !(std::fabs(y) < kMaxGrid)) too_large(shape);
    return {static_cast<cl::cInt>(std::llround(x)), static_cast<cl::cInt>(std::llround(y))};
  }

  Vec2 mm(const cl::IntPoint& p) const {
    return {static_cast<double>(p.X) * unit_ + options_.origin.x, static_cast<double>(p.Y) * unit_ + options_.origin.y};
  }

  // The subpath in user space, within the tolerance once transformed.
  Polyline user_line(const Subpath& subpath, const Shape& shape) {
    const double stretch = std::max(shape.to_mm.max_stretch(), 1e-300);
    Polyline line = flatten(subpath, options_.tolerance_mm / stretch);
    points_ += line.size();
    if (points_ > options_.max_points)
      throw SvgError(shape.where, "the drawing flattens to more than " + std::to_string(options_.max_points) +
                                      " points at this resolution: import it smaller or with a coarser --cpm");
    return line;
  }

  void fill(const Shape& shape) {
    cl::Paths paths;
    for (const Subpath& subpath : shape.subpaths) {
      cl::Path path;
      for (Vec2 p : user_line(subpath, shape)) path.push_back(grid(shape.to_mm(p), shape));
      paths.push_back(std::move(path));
    }
    const cl::PolyFillType rule = shape.paint.fill_rule == FillRule::evenodd ? cl::pftEvenOdd : cl::pftNonZero;
    cl::Clipper clipper;
    clipper.AddPaths(paths, cl::ptSubject, true);
    cl::Paths filled;
    clipper.Execute(cl::ctUnion, filled, rule, rule);
    material_.insert(material_.end(), filled.begin(), filled.end());
  }

  // Offset in user space, on a grid that is as fine there as unit_ is after the transform.
  void stroke_outline(const Shape& shape) {
    const double stretch = std::max(shape.to_mm.max_stretch(), 1e-300);
    const double user_unit = unit_ / stretch;
    std::vector<Polyline> lines;
    Vec2 low{INFINITY, INFINITY};
    for (const Subpath& subpath : shape.subpaths) {
      lines.push_back(user_line(subpath, shape));
      for (Vec2 p : lines.back()) low = {std::min(low.x, p.x), std::min(low.y, p.y)};
    }
    const Paint& paint = shape.paint;
    const cl::JoinType join = paint.join == LineJoin::round ? cl::jtRound : paint.join == LineJoin::miter ? cl::jtMiter : cl::jtSquare;
    const cl::EndType open_end = paint.cap == LineCap::round ? cl::etOpenRound
                                 : paint.cap == LineCap::square ? cl::etOpenSquare : cl::etOpenButt;
    cl::ClipperOffset offset(paint.miter_limit, kGridPerTolerance);
    for (std::size_t i = 0; i < lines.size(); ++i) {
      cl::Path path;
      for (Vec2 p : lines[i]) {
        const double x = (p.x - low.x) / user_unit, y = (p.y - low.y) / user_unit;
        if (!(x < kMaxGrid) || !(y < kMaxGrid)) too_large(shape);
        path.push_back({static_cast<cl::cInt>(std::llround(x)), static_cast<cl::cInt>(std::llround(y))});
      }
      offset.AddPath(path, join, shape.subpaths[i].closed ? cl::etClosedLine : open_end);
    }
    cl::Paths outline;
    offset.Execute(outline, paint.stroke_width / 2 / user_unit);
    const bool mirrored = shape.to_mm.determinant() < 0;
    for (cl::Path& path : outline) {
      for (cl::IntPoint& q : path)
        q = grid(shape.to_mm({static_cast<double>(q.X) * user_unit + low.x, static_cast<double>(q.Y) * user_unit + low.y}), shape);
      if (mirrored) std::reverse(path.begin(), path.end());  // outer contours stay positive for the union
      material_.push_back(std::move(path));
    }
  }

  void centerlines(const Shape& shape, std::vector<Centerline>& out) {
    for (const Subpath& subpath : shape.subpaths) {
      Centerline c{user_line(subpath, shape), subpath.closed};
      for (Vec2& p : c.line) p = shape.to_mm(p);
      out.push_back(std::move(c));
    }
  }

  // A renderer shows only what lies inside the root viewport: what reaches farther out than the flattening
  // tolerance is cut off at its edges. True when something was.
  bool clip_to_viewport(const SvgDrawing& drawing, cl::Paths& material, std::vector<Centerline>& centerlines) const {
    const double slack = options_.tolerance_mm;
    const auto outside = [&](Vec2 p) {
      return p.x < -slack || p.y < -slack || p.x > drawing.width_mm + slack || p.y > drawing.height_mm + slack;
    };
    const bool material_outside = std::any_of(material.begin(), material.end(), [&](const cl::Path& path) {
      return std::any_of(path.begin(), path.end(), [&](const cl::IntPoint& q) { return outside(mm(q)); });
    });
    const bool lines_outside = std::any_of(centerlines.begin(), centerlines.end(), [&](const Centerline& c) {
      return std::any_of(c.line.begin(), c.line.end(), outside);
    });
    if (!material_outside && !lines_outside) return false;
    const auto to_grid = [&](Vec2 p) {
      const double x = (p.x - options_.origin.x) / unit_, y = (p.y - options_.origin.y) / unit_;
      if (!(std::fabs(x) < kMaxGrid) || !(std::fabs(y) < kMaxGrid))
        throw SvgError(drawing.root, "the viewport lies too far from the drawing for its resolution");
      return cl::IntPoint{static_cast<cl::cInt>(std::llround(x)), static_cast<cl::cInt>(std::llround(y))};
    };
    const cl::Path viewport{to_grid({0, 0}), to_grid({drawing.width_mm, 0}), to_grid({drawing.width_mm, drawing.height_mm}),
                            to_grid({0, drawing.height_mm})};
    if (material_outside) {
      cl::Clipper clipper;
      clipper.AddPaths(material, cl::ptSubject, true);
      clipper.AddPath(viewport, cl::ptClip, true);
      cl::Paths inside;
      clipper.Execute(cl::ctIntersection, inside, cl::pftNonZero, cl::pftNonZero);
      material = union_nonzero(inside, false);  // outer contours each followed by their islands again
    }
    if (lines_outside) {
      std::vector<Centerline> kept;
      for (Centerline& c : centerlines) {
        if (std::none_of(c.line.begin(), c.line.end(), outside)) {
          kept.push_back(std::move(c));
          continue;
        }
        cl::Path path;
        for (Vec2 p : c.line) path.push_back(to_grid(p));
        if (c.closed && !c.line.empty()) path.push_back(to_grid(c.line.front()));
        cl::Clipper clipper;
        clipper.AddPath(path, cl::ptSubject, false);
        clipper.AddPath(viewport, cl::ptClip, true);
        cl::PolyTree tree;
        clipper.Execute(cl::ctIntersection, tree, cl::pftNonZero, cl::pftNonZero);
        cl::Paths pieces;
        cl::OpenPathsFromPolyTree(tree, pieces);
        for (const cl::Path& piece : pieces) kept.push_back({contour(piece), false});  // the pieces of a cut loop are open
      }
      centerlines = std::move(kept);
    }
    return true;
  }

  Polyline contour(const cl::Path& path) const {
    Polyline line;
    line.reserve(path.size());
    for (const cl::IntPoint& p : path) line.push_back(mm(p));
    return line;
  }

  const RegionOptions& options_;
  double unit_;
  std::size_t points_ = 0;
  cl::Paths material_;
};

}  // namespace

Region material_region(const SvgDrawing& drawing, const RegionOptions& options) {
  try {
    return Builder(options).build(drawing);
  } catch (const cl::clipperException& e) {
    throw SvgError({}, std::string("the drawing's coordinates are beyond the region grid: ") + e.what());
  }
}

}  // namespace vepro::drawing
