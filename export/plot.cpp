// Stream plotting: selection by run (--pass) or level, projection, the plot area's scale, pixel-tolerance decimation.
#include "plot.h"

#include "counted.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace vepro::output {
namespace {

// Margins around the plot area: the title above, tick labels left and below.
constexpr double kLeft = 78, kRight = 24, kTop = 64, kBottom = 56;

struct Point2 {
  drawing::Vec2 at;
  MoveKind kind;  // of the move ending here
  bool drawn;     // the move ending here is selected
};

std::vector<Stroke> decimate(const std::vector<Point2>& points, double tolerance) {
  std::vector<Stroke> strokes;
  bool open = false;
  for (std::size_t i = 1; i < points.size(); ++i) {
    if (!points[i].drawn) {
      open = false;
      continue;
    }
    if (!open || strokes.back().kind != points[i].kind) strokes.push_back({{points[i - 1].at}, points[i].kind});
    open = true;
    Stroke& stroke = strokes.back();
    const bool stroke_ends = i + 1 == points.size() || !points[i + 1].drawn || points[i + 1].kind != points[i].kind;
    const drawing::Vec2 d = points[i].at - stroke.points.back();
    if (stroke_ends || std::hypot(d.x, d.y) >= tolerance) stroke.points.push_back(points[i].at);
  }
  return strokes;
}

std::string thousands(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  const std::string digits = text;
  const std::size_t sign = digits[0] == '-' ? 1 : 0, dot = std::min(digits.find('.'), digits.size());
  std::string out = digits.substr(0, sign);
  for (std::size_t i = sign; i < dot; ++i) {
    out += digits[i];
    if (i + 1 < dot && (dot - i - 1) % 3 == 0) out += ',';
  }
  return out + digits.substr(dot);
}

}  // namespace

const char* view_name(View view) {
  switch (view) {
    case View::kTop:
      return "top";
    case View::kFront:
      return "front";
    case View::kSide:
      return "side";
    case View::kIsometric:
      break;
  }
  return "iso";
}

std::optional<View> parse_view(const std::string& name) {
  for (View v : {View::kTop, View::kFront, View::kSide, View::kIsometric})
    if (name == view_name(v)) return v;
  return std::nullopt;
}

drawing::Vec2 project_mm(View view, double x, double y, double z) {
  switch (view) {
    case View::kTop:
      return {x, y};
    case View::kFront:
      return {x, z};
    case View::kSide:
      return {y, z};
    case View::kIsometric:
      break;
  }
  return {(x + y) / std::sqrt(2.0), (-x + y + 2.0 * z) / std::sqrt(6.0)};
}

Colour kind_colour(MoveKind kind) {
  switch (kind) {
    case MoveKind::kRapid:
      return {30, 90, 230};
    case MoveKind::kPlunge:
      return {0, 160, 60};
    case MoveKind::kCut:
      break;
  }
  return {220, 20, 20};
}

std::size_t Picture::segments() const {
  std::size_t n = 0;
  for (const Stroke& s : strokes) n += s.points.size() - 1;
  return n;
}

Picture project(const std::vector<StreamPoint>& stream, View view, const PlotOptions& options) {
  if (stream.size() < 2) throw std::invalid_argument("needs at least two setpoints to draw a move");
  const StreamParts parts = split_parts(stream);
  if (options.pass > parts.runs.size())
    throw std::invalid_argument("--pass " + std::to_string(options.pass) + ": the stream has " +
                                counted(parts.runs.size(), "run", "runs") + " (feed moves between rapids)");
  if (options.level > parts.level_z.size())
    throw std::invalid_argument("--level " + std::to_string(options.level) + ": the stream has " +
                                counted(parts.level_z.size(), "level", "levels"));
  // Both together select the run only when it lies on that level: anything else would be an empty picture.
  if (options.pass && options.level && parts.runs[options.pass - 1].level != options.level)
    throw std::invalid_argument("--pass " + std::to_string(options.pass) + ": run " + std::to_string(options.pass) + " lies on level " +
                                std::to_string(parts.runs[options.pass - 1].level) + ", not on --level " +
                                std::to_string(options.level) + ": together they select nothing");
  const double mm = 1 / options.counts_per_mm;
  const std::vector<MoveKind> kinds = move_kinds(stream);
  std::vector<Point2> points(stream.size());
  std::vector<bool> selected(stream.size(), true);
  for (std::size_t i = 0; i < stream.size(); ++i) {
    const StreamPoint& p = stream[i];
    const std::uint32_t run = parts.run_of[i];
    if (options.pass && run != options.pass) selected[i] = false;
    if (options.level && (run == 0 || parts.runs[run - 1].level != options.level)) selected[i] = false;
    points[i] = {project_mm(view, p.x * mm, p.y * mm, p.z * mm), kinds[i], i > 0 && selected[i]};
  }
  if (options.pass || options.level) selected[0] = false;

  // Extent of what is drawn (each drawn move's two ends) and of the stock.
  double min_u = std::numeric_limits<double>::infinity(), min_v = min_u, max_u = -min_u, max_v = -min_u;
  const auto extend = [&](drawing::Vec2 q) {
    min_u = std::min(min_u, q.x), max_u = std::max(max_u, q.x), min_v = std::min(min_v, q.y), max_v = std::max(max_v, q.y);
  };
  for (std::size_t i = 1; i < points.size(); ++i)
    if (points[i].drawn) extend(points[i - 1].at), extend(points[i].at);
  std::vector<std::array<drawing::Vec2, 2>> stock_edges;
  if (options.stock) {
    const Box& b = *options.stock;
    const auto corner = [&](int k) {
      return project_mm(view, k & 1 ? b.max[0] : b.min[0], k & 2 ? b.max[1] : b.min[1], k & 4 ? b.max[2] : b.min[2]);
    };
    for (int k = 0; k < 8; ++k)
      for (int bit : {1, 2, 4})
        if (!(k & bit)) stock_edges.push_back({corner(k), corner(k | bit)}), extend(corner(k)), extend(corner(k | bit));
  }

  const auto project_outlines = [&](const std::vector<std::vector<std::array<double, 3>>>& curves) {
    std::vector<std::vector<drawing::Vec2>> out;
    for (const auto& curve : curves) {
      auto& line = out.emplace_back();
      for (const auto& p : curve) line.push_back(project_mm(view, p[0] * mm, p[1] * mm, p[2] * mm)), extend(line.back());
    }
    return out;
  };
  std::vector<std::vector<drawing::Vec2>> outline = project_outlines(options.outline), not_cut = project_outlines(options.not_cut);

  Picture picture;
  picture.view = view;
  picture.width = options.width, picture.height = options.height;
  picture.left = kLeft, picture.top = kTop, picture.right = options.width - kRight, picture.bottom = options.height - kBottom;
  const double area_w = picture.right - picture.left, area_h = picture.bottom - picture.top;
  const double span_u = std::max(max_u - min_u, 1e-3), span_v = std::max(max_v - min_v, 1e-3);
  picture.px_per_mm = 0.94 * std::min(area_w / span_u, area_h / span_v);  // a little room inside the frame
  picture.u0 = (picture.left + picture.right) / 2 - (min_u + max_u) / 2 * picture.px_per_mm;
  picture.v0 = (picture.top + picture.bottom) / 2 + (min_v + max_v) / 2 * picture.px_per_mm;
  for (Point2& p : points) p.at = picture.pixel(p.at);
  for (auto& e : stock_edges) picture.stock_edges.push_back({picture.pixel(e[0]), picture.pixel(e[1])});
  for (auto* lines : {&outline, &not_cut})
    for (auto& line : *lines)
      for (drawing::Vec2& q : line) q = picture.pixel(q);
  picture.outline = std::move(outline), picture.not_cut = std::move(not_cut);

  const StreamFigures f = measure(stream, options.counts_per_mm, selected);
  picture.title = (options.title.empty() ? std::string() : options.title + ": ") + view_name(view) + " view";
  if (options.pass) picture.title += ", run " + std::to_string(options.pass) + " of " + std::to_string(parts.runs.size());
  if (options.level)
    picture.title += ", level " + std::to_string(options.level) + " of " + std::to_string(parts.level_z.size()) + " (Z " +
                     thousands(parts.level_z[options.level - 1] * mm, 3) + " mm)";
  picture.subtitle = thousands(double(f.setpoints), 0) + " setpoints, cutting " + thousands(f.cutting_mm, 1) + " mm, rapid " +
                     thousands(f.rapid_mm, 1) + " mm, " + counted(parts.runs.size(), "run", "runs") + " on " +
                     counted(parts.level_z.size(), "level", "levels");
  if (!picture.not_cut.empty())
    picture.subtitle += ", " + counted(picture.not_cut.size(), "outline", "outlines") + " no tool could enter (not cut)";

  for (double tolerance = 0.5;; tolerance *= 2) {
    picture.strokes = decimate(points, tolerance);
    if (picture.segments() <= options.max_segments || tolerance > options.width + options.height) break;
  }
  return picture;
}

}  // namespace vepro::output
