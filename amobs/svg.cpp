// SVG plots written directly (no dependency): one <path> per curve, fitted to an 800 px wide view box.
#include "svg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace vepro::amobs {
namespace {

void append_path(std::string& out, const Polyline& curve, double x0, double y1, double scale, const char* colour,
                 double width) {
  if (curve.points.empty()) return;
  out += "<path fill=\"none\" stroke=\"";
  out += colour;
  char buf[96];
  std::snprintf(buf, sizeof buf, "\" stroke-width=\"%.2f\" d=\"", width);
  out += buf;
  // Dense curves are thinned to about one point per 0.5 px; the ends are always kept.
  double last_x = NAN, last_y = NAN;
  for (std::size_t i = 0; i < curve.points.size(); ++i) {
    const double x = (curve.points[i].x - x0) * scale, y = (y1 - curve.points[i].y) * scale;
    const bool end = i == 0 || i + 1 == curve.points.size();
    if (!end && std::hypot(x - last_x, y - last_y) < 0.5) continue;
    std::snprintf(buf, sizeof buf, "%c%.2f %.2f", i == 0 ? 'M' : 'L', x, y);
    out += buf;
    last_x = x, last_y = y;
  }
  if (curve.closed) out += "Z";
  out += "\"/>\n";
}

}  // namespace

std::string svg_plot(std::span<const Polyline> base_sets, std::span<const OffsetFamily> offsets) {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  auto extend = [&](const Polyline& c) {
    for (Point p : c.points) x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
  };
  for (const Polyline& c : base_sets) extend(c);
  for (const OffsetFamily& f : offsets)
    for (const Polyline& c : f.curves) extend(c);
  if (!(x1 >= x0)) x0 = y0 = 0, x1 = y1 = 1;
  const double margin = 0.02 * std::max({x1 - x0, y1 - y0, 1.0});
  x0 -= margin, y0 -= margin, x1 += margin, y1 += margin;
  const double scale = 800 / (x1 - x0);
  char head[160];
  std::snprintf(head, sizeof head,
                "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"800\" height=\"%.0f\" viewBox=\"0 0 800 %.2f\">\n",
                (y1 - y0) * scale, (y1 - y0) * scale);
  std::string out = head;
  out += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (const OffsetFamily& f : offsets)
    for (const Polyline& c : f.curves) append_path(out, c, x0, y1, scale, f.radius > 0 ? "#1f5fbf" : "#c0392b", 0.8);
  for (const Polyline& c : base_sets) append_path(out, c, x0, y1, scale, "black", 1.2);
  out += "</svg>\n";
  return out;
}

}  // namespace vepro::amobs
