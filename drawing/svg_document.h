// The SVG document as the renderer sees it: drawn shapes (path data in user space), their transform to
// millimetres and their resolved paint, read with pugixml; positions and warnings by line:column.
#pragma once

#include "svg_path.h"

#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace vepro::drawing {

struct SourcePosition {
  std::size_t line = 1, column = 1;  // 1-based; columns count bytes
};

// Malformed or unsupported SVG, at a position in the document.
struct SvgError : std::runtime_error {
  SvgError(SourcePosition where, const std::string& what) : std::runtime_error(what), where(where) {}
  SourcePosition where;
};

// Something the importer read but did not apply (or a note on what it did), at an element.
struct SvgWarning {
  SourcePosition where;
  std::string message;
};
using WarningSink = std::function<void(const SvgWarning&)>;

// x' = a x + c y + e, y' = b x + d y + f (the SVG matrix(a b c d e f)).
struct Affine {
  double a = 1, b = 0, c = 0, d = 1, e = 0, f = 0;
  Vec2 operator()(Vec2 p) const { return {a * p.x + c * p.y + e, b * p.x + d * p.y + f}; }
  // (this * other)(p) = this(other(p)): `other` is applied first.
  Affine operator*(const Affine& o) const {
    return {a * o.a + c * o.b, b * o.a + d * o.b, a * o.c + c * o.d, b * o.c + d * o.d,
            a * o.e + c * o.f + e, b * o.e + d * o.f + f};
  }
  double determinant() const { return a * d - b * c; }
  double max_stretch() const;  // largest singular value: how much a user-space length can grow
};

enum class FillRule { nonzero, evenodd };
enum class LineJoin { miter, round, bevel };
enum class LineCap { butt, round, square };

// What the renderer paints for one element; invisible paint (none, zero opacity, hidden) is already false.
struct Paint {
  bool fill = true;
  FillRule fill_rule = FillRule::nonzero;
  bool stroke = false;
  double stroke_width = 1;  // user units
  LineJoin join = LineJoin::miter;
  LineCap cap = LineCap::butt;
  double miter_limit = 4;
};

struct Shape {
  std::vector<Subpath> subpaths;  // user space
  Affine to_mm;                   // user space -> drawing millimetres, y up (see SvgDrawing)
  Paint paint;
  std::string element;            // tag name, for messages
  SourcePosition where;           // of the element
};

// The drawing's frame: millimetres at its physical size (viewBox and width/height with units, px at 96/in),
// x to the right, y up, origin at the bottom-left corner of the viewport.
struct SvgDrawing {
  std::vector<Shape> shapes;       // in paint order, only elements that paint something
  double width_mm = 0, height_mm = 0;  // the viewport (0 when the root gives no size and no viewBox)
  SourcePosition root;                 // of the <svg> element, for messages about the whole drawing
};

// Refuses with SvgError: malformed XML, a root that is not <svg>, bad path data, lengths, transforms or points,
// <use> cycles. Applies <style> rules of type, class and id selectors; warns about (and otherwise ignores) other
// rules and selectors, text, images, clip paths, masks, filters, markers.
SvgDrawing read_drawing(std::string_view svg, const WarningSink& warn);

// Line and column of a byte offset in `text`.
SourcePosition position_of(std::string_view text, std::size_t offset);

}  // namespace vepro::drawing
