// Stream plotting: projection, pixel-tolerance decimation, SVG output and a plain line rasterizer.
#include "plot.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace vepro::cases {
namespace {

Vec2 projected(const StreamPoint& p, View view) {
  switch (view) {
    case View::kTop:
      return {p.x, p.y};
    case View::kFront:
      return {p.x, p.z};
    case View::kIsometric:
      break;
  }
  return {(double(p.x) + p.y) / std::sqrt(2.0), (-double(p.x) + p.y + 2.0 * p.z) / std::sqrt(6.0)};
}

std::vector<Stroke> decimate(const std::vector<Vec2>& pixels, const std::vector<StreamPoint>& stream, double tolerance) {
  std::vector<Stroke> strokes;
  for (std::size_t i = 1; i < pixels.size(); ++i) {
    const bool rapid = stream[i].rapid;
    if (strokes.empty() || strokes.back().rapid != rapid) {
      strokes.push_back({{pixels[i - 1]}, rapid});
    }
    Stroke& stroke = strokes.back();
    const bool stroke_ends = i + 1 == pixels.size() || stream[i + 1].rapid != rapid;
    const Vec2 d = pixels[i] - stroke.points.back();
    if (stroke_ends || std::hypot(d.x, d.y) >= tolerance) stroke.points.push_back(pixels[i]);
  }
  return strokes;
}

void draw_line(Image& image, Vec2 a, Vec2 b, Rgb colour) {
  int x0 = static_cast<int>(std::lround(a.x)), y0 = static_cast<int>(std::lround(a.y));
  const int x1 = static_cast<int>(std::lround(b.x)), y1 = static_cast<int>(std::lround(b.y));
  const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  int error = dx + dy;
  while (true) {
    if (x0 >= 0 && y0 >= 0 && x0 < image.width && y0 < image.height) image.at(x0, y0) = colour;
    if (x0 == x1 && y0 == y1) return;
    const int e2 = 2 * error;
    if (e2 >= dy) error += dy, x0 += sx;
    if (e2 <= dx) error += dx, y0 += sy;
  }
}

}  // namespace

const char* view_name(View view) {
  switch (view) {
    case View::kTop:
      return "top";
    case View::kFront:
      return "front";
    case View::kIsometric:
      break;
  }
  return "iso";
}

std::size_t Picture::segments() const {
  std::size_t n = 0;
  for (const Stroke& s : strokes) n += s.points.size() - 1;
  return n;
}

Picture project(const std::vector<StreamPoint>& stream, View view, const PlotOptions& options) {
  std::vector<Vec2> pixels;
  pixels.reserve(stream.size());
  double min_u = std::numeric_limits<double>::infinity(), min_v = min_u, max_u = -min_u, max_v = -min_u;
  for (const StreamPoint& p : stream) {
    const Vec2 q = projected(p, view);
    min_u = std::min(min_u, q.x), max_u = std::max(max_u, q.x), min_v = std::min(min_v, q.y), max_v = std::max(max_v, q.y);
    pixels.push_back(q);
  }
  const double inner_w = options.width - 2.0 * options.margin, inner_h = options.height - 2.0 * options.margin;
  const double span_u = max_u - min_u, span_v = max_v - min_v;
  const double scale = (span_u > 0 || span_v > 0) ? std::min(span_u > 0 ? inner_w / span_u : 1e300,
                                                             span_v > 0 ? inner_h / span_v : 1e300)
                                                  : 1.0;
  // Centred, v up on the page.
  const double offset_u = options.margin + (inner_w - span_u * scale) / 2;
  const double offset_v = options.margin + (inner_h - span_v * scale) / 2;
  for (Vec2& q : pixels) q = {offset_u + (q.x - min_u) * scale, options.height - (offset_v + (q.y - min_v) * scale)};

  Picture picture{view, options.width, options.height, {}};
  for (double tolerance = 0.5;; tolerance *= 2) {
    picture.strokes = decimate(pixels, stream, tolerance);
    if (picture.segments() <= options.max_segments || tolerance > options.width + options.height) break;
  }
  return picture;
}

std::string to_svg(const Picture& picture) {
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << picture.width << "\" height=\"" << picture.height
      << "\" viewBox=\"0 0 " << picture.width << ' ' << picture.height << "\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"8\" y=\"16\" font-family=\"sans-serif\" font-size=\"14\">" << view_name(picture.view)
      << " view: cutting red, rapid blue</text>\n";
  svg.setf(std::ios::fixed);
  svg.precision(1);
  for (const Stroke& stroke : picture.strokes) {
    svg << "<polyline fill=\"none\" stroke-width=\"0.6\" stroke=\"" << (stroke.rapid ? "#0000ff" : "#ff0000")
        << "\" points=\"";
    for (std::size_t i = 0; i < stroke.points.size(); ++i)
      svg << (i ? " " : "") << stroke.points[i].x << ',' << stroke.points[i].y;
    svg << "\"/>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

Image rasterize(const Picture& picture) {
  Image image(picture.width, picture.height);
  for (const Stroke& stroke : picture.strokes)
    for (std::size_t i = 1; i < stroke.points.size(); ++i)
      draw_line(image, stroke.points[i - 1], stroke.points[i], stroke.rapid ? kRapidColour : kCutColour);
  return image;
}

}  // namespace vepro::cases
