// Reads an SVG with pugixml into the shapes a renderer would paint: cascades paint properties (attributes,
// <style> rules, style=, inheritance), composes transforms and viewports, expands <use>, and turns basic shapes into path data.
#include "svg_document.h"

#include "svg_attributes.h"
#include "svg_stylesheet.h"

#include <pugixml.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <unordered_map>

namespace vepro::drawing {
namespace {

using svg::ValueError;

// Elements whose content is only drawn when referenced, or never: skipped silently.
constexpr std::array<std::string_view, 20> kNotRendered{
    "defs",   "symbol",      "linearGradient", "radialGradient", "pattern", "marker", "title",
    "desc",   "metadata",    "script",         "view",           "cursor",  "font",   "font-face",
    "filter", "color-profile", "animate",      "animateTransform", "animateMotion", "set"};
// Drawn by a browser, not by this importer: a warning each.
constexpr std::array<std::string_view, 7> kIgnoredDrawn{"text", "image", "foreignObject", "video", "audio",
                                                        "iframe", "canvas"};

template <std::size_t N>
bool contains(const std::array<std::string_view, N>& list, std::string_view name) {
  return std::find(list.begin(), list.end(), name) != list.end();
}

// "<name>" for messages (built by appending: GCC 12 warns falsely on "<" + std::string(...)).
std::string tag(std::string_view name) {
  std::string s = "<";
  s.append(name);
  s += '>';
  return s;
}

std::string_view local_name(std::string_view name) {
  const auto colon = name.find(':');
  return colon == std::string_view::npos ? name : name.substr(colon + 1);
}

// The properties that inherit (SVG 1.1 §11, §15), resolved as far as the importer needs them.
struct Style {
  bool fill = true, stroke = false, visible = true;
  double fill_opacity = 1, stroke_opacity = 1;
  FillRule fill_rule = FillRule::nonzero;
  double stroke_width = 1;
  LineJoin join = LineJoin::miter;
  LineCap cap = LineCap::butt;
  double miter_limit = 4;
};

struct Viewport {
  double width = 0, height = 0;  // user units, the base of percentages
  double diagonal() const { return std::hypot(width, height) / std::numbers::sqrt2; }
};

// viewBox -> viewport (SVG 1.1 §7.8), or identity without a viewBox.
Affine viewbox_transform(const std::vector<double>& box, std::string_view aspect, double width, double height) {
  if (box.size() != 4 || !(width > 0) || !(height > 0)) return {};
  double sx = width / box[2], sy = height / box[3];
  aspect = svg::trim(aspect);
  if (aspect.starts_with("defer")) aspect = svg::trim(aspect.substr(5));
  const std::string_view align = aspect.substr(0, aspect.find(' '));
  if (align != "none") {
    const double s = aspect.ends_with("slice") ? std::max(sx, sy) : std::min(sx, sy);
    sx = sy = s;
  }
  double tx = -box[0] * sx, ty = -box[1] * sy;
  if (align.find("xMid") != std::string_view::npos || align.empty()) tx += (width - box[2] * sx) / 2;
  if (align.find("xMax") != std::string_view::npos) tx += width - box[2] * sx;
  if (align.find("YMid") != std::string_view::npos || align.empty()) ty += (height - box[3] * sy) / 2;
  if (align.find("YMax") != std::string_view::npos) ty += height - box[3] * sy;
  return {sx, 0, 0, sy, tx, ty};
}

Subpath line_path(std::vector<Vec2> points, bool closed) {
  Subpath s;
  for (std::size_t i = 1; i < points.size(); ++i) s.segments.emplace_back(LineSegment{points[i - 1], points[i]});
  if (closed && points.size() > 1 && (points.back().x != points.front().x || points.back().y != points.front().y))
    s.segments.emplace_back(LineSegment{points.back(), points.front()});
  if (points.size() == 1) s.segments.emplace_back(LineSegment{points[0], points[0]});  // a dot, for round caps
  s.closed = closed;
  return s;
}

Subpath ellipse_path(Vec2 centre, double rx, double ry) {
  Subpath s;
  s.segments.emplace_back(ArcSegment{centre, rx, ry, 0, 0, 2 * std::numbers::pi});
  s.closed = true;
  return s;
}

// A rectangle with elliptical corners, clockwise on screen from the end of the top-left corner.
Subpath rect_path(double x, double y, double w, double h, double rx, double ry) {
  if (rx <= 0 || ry <= 0) return line_path({{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}}, true);
  const double pi = std::numbers::pi;
  Subpath s;
  const auto line = [&](Vec2 a, Vec2 b) {
    if (a.x != b.x || a.y != b.y) s.segments.emplace_back(LineSegment{a, b});
  };
  const auto corner = [&](double cx, double cy, double from) {
    s.segments.emplace_back(ArcSegment{{cx, cy}, rx, ry, 0, from, pi / 2});
  };
  line({x + rx, y}, {x + w - rx, y});
  corner(x + w - rx, y + ry, -pi / 2);
  line({x + w, y + ry}, {x + w, y + h - ry});
  corner(x + w - rx, y + h - ry, 0);
  line({x + w - rx, y + h}, {x + rx, y + h});
  corner(x + rx, y + h - ry, pi / 2);
  line({x, y + h - ry}, {x, y + ry});
  corner(x + rx, y + ry, pi);
  s.closed = true;
  return s;
}

class Reader {
 public:
  Reader(std::string_view text, const WarningSink& warn) : buffer_(text), warn_(warn) {
    for (std::size_t i = 0; i < buffer_.size(); ++i)
      if (buffer_[i] == '\n') line_starts_.push_back(i + 1);
  }

  SvgDrawing read() {
    const pugi::xml_parse_result parsed =
        document_.load_buffer_inplace(buffer_.data(), buffer_.size(), pugi::parse_default, pugi::encoding_utf8);
    if (!parsed) throw SvgError(position(static_cast<std::size_t>(parsed.offset)), std::string("XML: ") + parsed.description());
    const pugi::xml_node root = document_.document_element();
    if (local_name(root.name()) != "svg") throw SvgError(where(root), "the root element is not <svg>");
    collect_ids_and_sheets(root);
    drawing_.root = where(root);
    root_viewport(root);
    return std::move(drawing_);
  }

 private:
  SourcePosition position(std::size_t offset) const {
    const auto line = std::upper_bound(line_starts_.begin(), line_starts_.end(), offset) - line_starts_.begin();
    return {static_cast<std::size_t>(line) + 1, offset - (line == 0 ? 0 : line_starts_[line - 1]) + 1};
  }
  // Style sheets apply wherever they are (in <defs> too, as editors write them), so they are read first.
  void collect_ids_and_sheets(const pugi::xml_node& node) {
    for (pugi::xml_node n = node; n;) {  // depth first without recursion: documents may nest deeply
      if (n.type() == pugi::node_element) {
        if (const pugi::xml_attribute id = n.attribute("id")) ids_.emplace(id.value(), n);
        if (local_name(n.name()) == "style") add_sheet(n);
      }
      if (n.first_child()) {
        n = n.first_child();
        continue;
      }
      while (n && n != node && !n.next_sibling()) n = n.parent();
      if (!n || n == node) break;
      n = n.next_sibling();
    }
  }

  void add_sheet(const pugi::xml_node& style) {
    const auto not_applied = [&](std::size_t offset, const std::string& message) {
      if (warn_) warn_({position(offset), message});
    };
    const std::string_view type = svg::trim(style.attribute("type").value());
    if (!type.empty() && type != "text/css") {
      if (warn_) warn_({where(style), "<style type=\"" + std::string(type) + "\"> is not applied: only text/css is"});
      return;
    }
    for (const pugi::xml_node& text : style.children())
      if (text.type() == pugi::node_pcdata || text.type() == pugi::node_cdata)
        sheet_.add(text.value(), offset_of(text.value()), not_applied);
  }

  std::size_t offset_of(const char* p) const { return static_cast<std::size_t>(p - buffer_.data()); }
  // The element's '<'.
  SourcePosition where(const pugi::xml_node& node) const {
    const std::ptrdiff_t offset = node.offset_debug();
    return position(offset > 0 ? static_cast<std::size_t>(offset) - 1 : 0);
  }
  SourcePosition where(const pugi::xml_attribute& a, std::size_t inside = 0) const {
    return position(offset_of(a.value()) + inside);
  }
  void warn(const pugi::xml_node& node, const std::string& message) const {
    if (warn_) warn_({where(node), message});
  }
  [[noreturn]] void fail(const pugi::xml_attribute& a, const ValueError& e) const {
    throw SvgError(where(a, e.offset), std::string(a.name()) + ": " + e.what());
  }

  double length(const pugi::xml_node& node, const char* name, double percent_base, double fallback = 0) const {
    const pugi::xml_attribute a = node.attribute(name);
    if (!a) return fallback;
    try {
      return svg::parse_length(a.value(), percent_base);
    } catch (const ValueError& e) {
      fail(a, e);
    }
  }

  Affine transform_of(const pugi::xml_node& node) const {
    const pugi::xml_attribute a = node.attribute("transform");
    if (!a) return {};
    try {
      return svg::parse_transform(a.value());
    } catch (const ValueError& e) {
      fail(a, e);
    }
  }

  std::vector<double> view_box(const pugi::xml_node& node) const {
    const pugi::xml_attribute a = node.attribute("viewBox");
    if (!a) return {};
    try {
      std::vector<double> box = svg::parse_numbers(a.value());
      if (box.size() != 4) throw ValueError(0, "needs 4 numbers (min-x min-y width height)");
      if (!(box[2] > 0) || !(box[3] > 0)) throw ValueError(0, "width and height must be positive");
      return box;
    } catch (const ValueError& e) {
      fail(a, e);
    }
  }

  // The root's width/height (px; percentages and absence fall back to the viewBox) and the frame in mm, y up.
  void root_viewport(const pugi::xml_node& root) {
    const std::vector<double> box = view_box(root);
    const auto given = [&](const char* name) {
      const pugi::xml_attribute a = root.attribute(name);
      return a && !svg::is_percentage(a.value());
    };
    double width = given("width") ? length(root, "width", 0) : 0;
    double height = given("height") ? length(root, "height", 0) : 0;
    if (!box.empty()) {
      if (!given("width") && !given("height")) width = box[2], height = box[3];
      else if (!given("width")) width = height * box[2] / box[3];
      else if (!given("height")) height = width * box[3] / box[2];
    }
    if (given("width") != given("height") && box.empty())
      warn(root, "only one of width and height is given and there is no viewBox: the drawing's frame has no height");
    constexpr double kMmPerPx = 25.4 / 96;
    drawing_.width_mm = width * kMmPerPx;
    drawing_.height_mm = height * kMmPerPx;
    const Affine to_mm = Affine{1, 0, 0, -1, 0, drawing_.height_mm} * Affine{kMmPerPx, 0, 0, kMmPerPx, 0, 0};
    const Affine ctm = to_mm * transform_of(root) * viewbox_transform(box, root.attribute("preserveAspectRatio").value(), width, height);
    Style style;
    if (!apply_style(root, style)) return;
    const Viewport viewport = box.empty() ? Viewport{width, height} : Viewport{box[2], box[3]};
    children(root, style, ctm, viewport);
  }

  void children(const pugi::xml_node& node, const Style& style, const Affine& ctm, const Viewport& viewport) {
    for (const pugi::xml_node& child : node.children()) {
      if (child.type() == pugi::node_element) element(child, style, ctm, viewport);
    }
  }

  // Applies presentation attributes, then the style sheets' rules that match (by specificity), then style=
  // declarations: CSS's cascade, lowest first. False when the element and its content are not rendered
  // (display:none, opacity 0).
  bool apply_style(const pugi::xml_node& node, Style& style) {
    bool rendered = true;
    for (const pugi::xml_attribute& a : node.attributes()) {
      try {
        rendered &= property(node, a.name(), a.value(), style);
      } catch (const ValueError& e) {
        fail(a, ValueError(e.offset, e.what()));
      }
    }
    if (!sheet_.empty()) {
      for (const svg::Declaration* d :
           sheet_.matching(local_name(node.name()), node.attribute("id").value(), node.attribute("class").value())) {
        try {
          rendered &= property(node, d->name, d->value, style);
        } catch (const ValueError& e) {
          throw SvgError(position(d->offset + e.offset), "<style> rule " + std::string(d->name) + ": " + e.what());
        }
      }
    }
    if (const pugi::xml_attribute a = node.attribute("style")) {
      for (const auto& [name, value] : svg::parse_style(a.value())) {
        try {
          rendered &= property(node, name, value, style);
        } catch (const ValueError& e) {
          throw SvgError(where(a, static_cast<std::size_t>(value.data() - a.value()) + e.offset),
                         "style " + std::string(name) + ": " + e.what());
        }
      }
    }
    return rendered;
  }

  static double opacity(std::string_view value) {
    value = svg::trim(value);
    if (value.ends_with('%')) return svg::parse_number(value.substr(0, value.size() - 1)) / 100;
    return svg::parse_number(value);
  }

  bool property(const pugi::xml_node& node, std::string_view name, std::string_view value, Style& s) {
    value = svg::trim(value);
    if (value == "inherit") return true;
    const auto keyword = [&](std::initializer_list<std::string_view> allowed) {
      for (std::string_view k : allowed)
        if (value == k) return;
      throw ValueError(0, "unknown value '" + std::string(value) + "'");
    };
    if (name == "fill") s.fill = svg::paints(value);
    else if (name == "stroke") s.stroke = svg::paints(value);
    else if (name == "fill-opacity") s.fill_opacity = opacity(value);
    else if (name == "stroke-opacity") s.stroke_opacity = opacity(value);
    else if (name == "fill-rule") keyword({"nonzero", "evenodd"}), s.fill_rule = value == "evenodd" ? FillRule::evenodd : FillRule::nonzero;
    else if (name == "stroke-width") s.stroke_width = svg::parse_length(value, viewport_diagonal_);
    else if (name == "stroke-miterlimit") s.miter_limit = std::max(1.0, svg::parse_number(value));
    else if (name == "stroke-linejoin") {
      keyword({"miter", "round", "bevel", "miter-clip", "arcs"});
      s.join = value == "round" ? LineJoin::round : value == "bevel" ? LineJoin::bevel : LineJoin::miter;
    } else if (name == "stroke-linecap") {
      keyword({"butt", "round", "square"});
      s.cap = value == "round" ? LineCap::round : value == "square" ? LineCap::square : LineCap::butt;
    } else if (name == "visibility") s.visible = value == "visible";
    else if (name == "display") return value != "none";
    else if (name == "opacity") return opacity(value) > 0;
    else if ((name == "clip-path" || name == "mask" || name == "filter") && value != "none")
      warn(node, std::string(name) + " is ignored: the element is imported as if unclipped and unfiltered");
    else if ((name == "marker-start" || name == "marker-mid" || name == "marker-end" || name == "marker") && value != "none")
      warn(node, "markers are ignored");
    return true;
  }

  void element(const pugi::xml_node& node, Style style, Affine ctm, const Viewport& viewport) {
    const std::string_view name = local_name(node.name());
    if (name != node.name() && std::string_view(node.name()).substr(0, 4) != "svg:") return;  // editor metadata
    if (contains(kNotRendered, name)) return;
    if (++elements_ > kMaxElements)
      throw SvgError(where(node), "more than " + std::to_string(kMaxElements) + " elements once <use> is expanded");
    if (name == "style") return;  // its rules were read before the walk
    if (contains(kIgnoredDrawn, name)) {
      warn(node, tag(name) + " is ignored: only shapes are imported (convert text to paths)");
      return;
    }
    if (name == "clipPath" || name == "mask") return;  // referenced ones are warned about at the reference
    viewport_diagonal_ = viewport.diagonal();
    if (!apply_style(node, style)) return;
    const Nesting nesting(depth_);
    if (depth_ > kMaxDepth) throw SvgError(where(node), "elements nest more than " + std::to_string(kMaxDepth) + " deep");
    ctm = ctm * transform_of(node);
    if (name == "g" || name == "a") {
      children(node, style, ctm, viewport);
    } else if (name == "switch") {
      warn(node, "<switch>: only its first child is imported");
      for (const pugi::xml_node& child : node.children())
        if (child.type() == pugi::node_element) return element(child, style, ctm, viewport);
    } else if (name == "svg") {
      nested_viewport(node, node, style, ctm, viewport);
    } else if (name == "use") {
      use(node, style, ctm, viewport);
    } else if (!shape(node, name, style, ctm, viewport)) {
      warn(node, "unknown element " + tag(name) + " is ignored");
    }
  }

  // A nested <svg> or a <symbol> instanced by <use> (`sizing` gives x/y/width/height, `content` the viewBox).
  void nested_viewport(const pugi::xml_node& sizing, const pugi::xml_node& content, const Style& style, const Affine& ctm,
                       const Viewport& viewport) {
    const std::vector<double> box = view_box(content);
    const double width = length(sizing, "width", viewport.width, length(content, "width", viewport.width, viewport.width));
    const double height = length(sizing, "height", viewport.height, length(content, "height", viewport.height, viewport.height));
    Affine inner = ctm;
    if (sizing == content) inner = inner * Affine{1, 0, 0, 1, length(sizing, "x", viewport.width), length(sizing, "y", viewport.height)};
    inner = inner * viewbox_transform(box, content.attribute("preserveAspectRatio").value(), width, height);
    children(content, style, inner, box.empty() ? Viewport{width, height} : Viewport{box[2], box[3]});
  }

  void use(const pugi::xml_node& node, const Style& style, const Affine& ctm, const Viewport& viewport) {
    pugi::xml_attribute href = node.attribute("href");
    if (!href) href = node.attribute("xlink:href");
    const std::string_view ref = href ? svg::trim(href.value()) : std::string_view{};
    if (!ref.starts_with('#')) {
      warn(node, ref.empty() ? "<use> without href is ignored" : "<use> of an external document is ignored");
      return;
    }
    const auto target = ids_.find(ref.substr(1));
    if (target == ids_.end()) throw SvgError(where(href), "<use> refers to '" + std::string(ref) + "', which is not in the document");
    if (std::find(in_use_.begin(), in_use_.end(), target->second) != in_use_.end() || in_use_.size() > 64)
      throw SvgError(where(href), "<use> of '" + std::string(ref) + "' refers back to itself");
    in_use_.push_back(target->second);
    const Affine placed = ctm * Affine{1, 0, 0, 1, length(node, "x", viewport.width), length(node, "y", viewport.height)};
    const std::string_view kind = local_name(target->second.name());
    if (kind == "symbol" || kind == "svg") {
      Style inner = style;
      if (apply_style(target->second, inner)) {
        const Affine t = placed * transform_of(target->second);
        if (kind == "svg") nested_viewport(target->second, target->second, inner, t, viewport);
        else nested_viewport(node, target->second, inner, t, viewport);
      }
    } else {
      element(target->second, style, placed, viewport);
    }
    in_use_.pop_back();
  }

  std::vector<Vec2> points(const pugi::xml_node& node) const {
    const pugi::xml_attribute a = node.attribute("points");
    std::vector<double> numbers;
    try {
      numbers = svg::parse_numbers(a.value());
    } catch (const ValueError& e) {
      fail(a, e);
    }
    if (numbers.size() % 2 != 0) throw SvgError(where(a), "points: an odd number of coordinates");
    std::vector<Vec2> out;
    for (std::size_t i = 0; i + 1 < numbers.size(); i += 2) out.push_back({numbers[i], numbers[i + 1]});
    return out;
  }

  // False for an element that is not a shape.
  bool shape(const pugi::xml_node& node, std::string_view name, const Style& style, const Affine& ctm, const Viewport& vp) {
    std::vector<Subpath> subpaths;
    const double w = vp.width, h = vp.height, diagonal = vp.diagonal();
    if (name == "path") {
      const pugi::xml_attribute d = node.attribute("d");
      try {
        subpaths = parse_path_data(d.value());
      } catch (const PathSyntaxError& e) {
        throw SvgError(where(d, e.offset), std::string("path data: ") + e.what());
      }
    } else if (name == "rect") {
      const double width = length(node, "width", w), height = length(node, "height", h);
      double rx = length(node, "rx", w, -1), ry = length(node, "ry", h, -1);
      if (rx < 0) rx = ry;
      if (ry < 0) ry = rx;
      rx = std::clamp(rx, 0.0, width / 2), ry = std::clamp(ry, 0.0, height / 2);
      if (width > 0 && height > 0) subpaths.push_back(rect_path(length(node, "x", w), length(node, "y", h), width, height, rx, ry));
    } else if (name == "circle") {
      const double r = length(node, "r", diagonal);
      if (r > 0) subpaths.push_back(ellipse_path({length(node, "cx", w), length(node, "cy", h)}, r, r));
    } else if (name == "ellipse") {
      double rx = length(node, "rx", w, -1), ry = length(node, "ry", h, -1);
      if (rx < 0) rx = ry;  // SVG 2: auto
      if (ry < 0) ry = rx;
      if (rx > 0 && ry > 0) subpaths.push_back(ellipse_path({length(node, "cx", w), length(node, "cy", h)}, rx, ry));
    } else if (name == "line") {
      subpaths.push_back(line_path({{length(node, "x1", w), length(node, "y1", h)}, {length(node, "x2", w), length(node, "y2", h)}}, false));
    } else if (name == "polyline" || name == "polygon") {
      const std::vector<Vec2> p = points(node);
      if (!p.empty()) subpaths.push_back(line_path(p, name == "polygon"));
    } else {
      return false;
    }
    for (const Subpath& subpath : subpaths) segments_ += subpath.segments.size();
    if (segments_ > kMaxSegments)
      throw SvgError(where(node), "more than " + std::to_string(kMaxSegments) + " path segments once <use> is expanded");
    Paint paint;
    paint.fill = style.fill && style.fill_opacity > 0 && style.visible && name != "line";
    paint.fill_rule = style.fill_rule;
    paint.stroke = style.stroke && style.stroke_opacity > 0 && style.visible && style.stroke_width > 0;
    paint.stroke_width = style.stroke_width;
    paint.join = style.join;
    paint.cap = style.cap;
    paint.miter_limit = style.miter_limit;
    if (!subpaths.empty() && (paint.fill || paint.stroke))
      drawing_.shapes.push_back({std::move(subpaths), ctm, paint, std::string(name), where(node)});
    return true;
  }

  std::string buffer_;
  const WarningSink& warn_;
  std::vector<std::size_t> line_starts_;
  pugi::xml_document document_;
  std::unordered_map<std::string_view, pugi::xml_node> ids_;
  svg::StyleSheet sheet_;
  std::vector<pugi::xml_node> in_use_;
  double viewport_diagonal_ = 0;
  static constexpr std::size_t kMaxElements = 1'000'000;  // bounds <use> of <use> of ... (exponential growth)
  std::size_t elements_ = 0;
  static constexpr std::size_t kMaxSegments = 10'000'000;  // bounds the memory the shapes take
  std::size_t segments_ = 0;
  static constexpr int kMaxDepth = 256;  // the walk recurses
  int depth_ = 0;
  struct Nesting {
    explicit Nesting(int& depth) : depth(++depth) {}
    ~Nesting() { --depth; }
    int& depth;
  };
  SvgDrawing drawing_;
};

}  // namespace

double Affine::max_stretch() const {
  // Largest singular value of [[a c] [b d]].
  const double p = (a * a + b * b + c * c + d * d) / 2;
  const double q = std::sqrt(std::max(0.0, p * p - determinant() * determinant()));
  return std::sqrt(p + q);
}

SvgDrawing read_drawing(std::string_view svg, const WarningSink& warn) { return Reader(svg, warn).read(); }

SourcePosition position_of(std::string_view text, std::size_t offset) {
  SourcePosition p;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++p.line;
      p.column = 1;
    } else {
      ++p.column;
    }
  }
  return p;
}

}  // namespace vepro::drawing
