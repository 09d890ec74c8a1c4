// rsvg-convert masks via libpng's simplified API, a scanline rasterizer for base sets, IoU.
#include "svg_raster.h"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace vepro::drawing::test {

bool Mask::inside(std::size_t i) const { return coverage[i] >= kCoverage; }

Mask render_with_rsvg(const std::string& svg_file, int width, int height, const std::string& scratch_png) {
  const std::string command = std::string(VEPRO_RSVG_CONVERT) + " -w " + std::to_string(width) + " -h " +
                              std::to_string(height) + " -o '" + scratch_png + "' '" + svg_file + "' 2>/dev/null";
  if (std::system(command.c_str()) != 0) throw std::runtime_error("rsvg-convert failed on " + svg_file);
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, scratch_png.c_str())) throw std::runtime_error(image.message);
  image.format = PNG_FORMAT_GA;
  std::vector<png_byte> pixels(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, pixels.data(), 0, nullptr)) throw std::runtime_error(image.message);
  Mask mask{static_cast<int>(image.width), static_cast<int>(image.height), {}};
  mask.coverage.resize(pixels.size() / 2);
  for (std::size_t i = 0; i < mask.coverage.size(); ++i) mask.coverage[i] = pixels[2 * i + 1] / 255.0f;
  return mask;
}

Mask rasterize(const std::vector<drawing::BaseSet>& sets, double cpm, double width_mm, double height_mm, int width, int height) {
  // Sub-rows per pixel (coverage error at most 1/128 on horizontal edges); along a row the coverage of each span is exact, so only horizontal edges are quantised.
  constexpr int kRows = 64;
  struct Edge {
    double x0, y0, x1, y1;  // y0 < y1
  };
  std::vector<Edge> edges;
  const double sx = width / (width_mm * cpm), sy = height / (height_mm * cpm);
  for (const drawing::BaseSet& set : sets) {
    if (!set.closed) continue;
    for (std::size_t i = 0; i < set.points.size(); ++i) {
      const drawing::CountPoint a = set.points[i], b = set.points[(i + 1) % set.points.size()];
      Edge e{a.x * sx, height - a.y * sy, b.x * sx, height - b.y * sy};
      if (e.y0 == e.y1) continue;
      if (e.y0 > e.y1) std::swap(e.x0, e.x1), std::swap(e.y0, e.y1);
      edges.push_back(e);
    }
  }
  std::sort(edges.begin(), edges.end(), [](const Edge& a, const Edge& b) { return a.y0 < b.y0; });
  Mask mask{width, height, std::vector<float>(static_cast<std::size_t>(width) * height)};
  std::vector<double> coverage(static_cast<std::size_t>(width) + 2), crossings;
  std::vector<const Edge*> active;
  std::size_t next = 0;
  for (int y = 0; y < height; ++y) {
    std::fill(coverage.begin(), coverage.end(), 0.0);
    for (int r = 0; r < kRows; ++r) {
      const double row = y + (r + 0.5) / kRows;
      while (next < edges.size() && edges[next].y0 <= row) active.push_back(&edges[next++]);
      std::erase_if(active, [&](const Edge* e) { return e->y1 <= row; });
      crossings.clear();
      for (const Edge* e : active)
        if (e->y0 <= row) crossings.push_back(e->x0 + (row - e->y0) / (e->y1 - e->y0) * (e->x1 - e->x0));
      std::sort(crossings.begin(), crossings.end());
      // coverage[] is a difference array of the row's exact span widths.
      const auto add = [&](double a, double b) {
        a = std::clamp(a, 0.0, double(width)), b = std::clamp(b, 0.0, double(width));
        if (b <= a) return;
        const int ia = static_cast<int>(a), ib = static_cast<int>(b);
        if (ia == ib) {
          coverage[ia] += b - a, coverage[ia + 1] -= b - a;
          return;
        }
        coverage[ia] += ia + 1 - a, coverage[ia + 1] -= ia + 1 - a;
        coverage[ia + 1] += 1, coverage[ib] -= 1;
        coverage[ib] += b - ib, coverage[ib + 1] -= b - ib;
      };
      for (std::size_t i = 0; i + 1 < crossings.size(); i += 2) add(crossings[i], crossings[i + 1]);
    }
    double sum = 0;
    for (int x = 0; x < width; ++x) {
      sum += coverage[x];
      mask.coverage[static_cast<std::size_t>(y) * width + x] = static_cast<float>(std::clamp(sum / kRows, 0.0, 1.0));
    }
  }
  return mask;
}

double intersection_over_union(const Mask& a, const Mask& b) {
  if (a.width != b.width || a.height != b.height) throw std::invalid_argument("masks of different sizes");
  std::size_t both = 0, either = 0;
  for (std::size_t i = 0; i < a.coverage.size(); ++i) {
    const bool in_a = a.inside(i), in_b = b.inside(i);
    if (in_a != in_b && std::fabs(a.coverage[i] - b.coverage[i]) <= kCoverageAgreement) continue;
    both += in_a && in_b;
    either += in_a || in_b;
  }
  return either == 0 ? 1.0 : static_cast<double>(both) / static_cast<double>(either);
}

}  // namespace vepro::drawing::test
