// Drawing a plot with cairo: grid, axes with ticks in mm, stock outline, the path by move kind, legend and title;
// one drawing routine for the PNG (an 8-bit palette written by libpng), SVG and PDF surfaces.
#include "plot.h"

#include <cerrno>
#include <cstring>
#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>
#include <fontconfig/fontconfig.h>
#include <png.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <unordered_map>

namespace vepro::output {
namespace {

void colour(cairo_t* cr, Colour c, double alpha = 1) { cairo_set_source_rgba(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0, alpha); }

// 1, 2 or 5 times a power of ten, the first at least `raw`.
double nice_step(double raw) {
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}

std::string tick_label(double value, double step) {
  char text[32];
  const int decimals = step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  std::snprintf(text, sizeof text, "%.*f", decimals, std::abs(value) < step / 2 ? 0.0 : value);
  return text;
}

const char* axis_name(View view, bool vertical) {
  switch (view) {
    case View::kTop:
      return vertical ? "Y (mm)" : "X (mm)";
    case View::kFront:
      return vertical ? "Z (mm)" : "X (mm)";
    case View::kSide:
      return vertical ? "Z (mm)" : "Y (mm)";
    case View::kIsometric:
      break;
  }
  return vertical ? "view plane, up (mm)" : "view plane, right (mm)";
}

void text_at(cairo_t* cr, const std::string& text, double x, double y, double align_x, double align_y) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  cairo_move_to(cr, x - e.x_bearing - align_x * e.width, y - e.y_bearing - align_y * e.height);
  cairo_show_text(cr, text.c_str());
}

void draw_axes(cairo_t* cr, const Picture& p) {
  const double step = nice_step(90 / p.px_per_mm);  // about one tick per 90 px, the same on both axes
  const double u_lo = (p.left - p.u0) / p.px_per_mm, u_hi = (p.right - p.u0) / p.px_per_mm;
  const double v_lo = (p.v0 - p.bottom) / p.px_per_mm, v_hi = (p.v0 - p.top) / p.px_per_mm;
  cairo_set_font_size(cr, 12);
  cairo_set_line_width(cr, 1);
  for (double u = std::ceil(u_lo / step) * step; u <= u_hi; u += step) {
    const double x = std::round(p.u0 + u * p.px_per_mm) + 0.5;
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, x, p.top), cairo_line_to(cr, x, p.bottom), cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, x, p.bottom), cairo_line_to(cr, x, p.bottom + 6), cairo_stroke(cr);
    text_at(cr, tick_label(u, step), x, p.bottom + 9, 0.5, 0);
  }
  for (double v = std::ceil(v_lo / step) * step; v <= v_hi; v += step) {
    const double y = std::round(p.v0 - v * p.px_per_mm) + 0.5;
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, p.left, y), cairo_line_to(cr, p.right, y), cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, p.left - 6, y), cairo_line_to(cr, p.left, y), cairo_stroke(cr);
    text_at(cr, tick_label(v, step), p.left - 9, y, 1, 0.5);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_rectangle(cr, p.left + 0.5, p.top + 0.5, p.right - p.left - 1, p.bottom - p.top - 1);
  cairo_stroke(cr);
  cairo_set_font_size(cr, 13);
  text_at(cr, axis_name(p.view, false), (p.left + p.right) / 2, p.bottom + 30, 0.5, 0);
  cairo_save(cr);
  cairo_translate(cr, 16, (p.top + p.bottom) / 2);
  cairo_rotate(cr, -M_PI / 2);
  text_at(cr, axis_name(p.view, true), 0, 0, 0.5, 0);
  cairo_restore(cr);
}

void draw_lines(cairo_t* cr, const std::vector<std::vector<drawing::Vec2>>& lines, Colour c, double width) {
  colour(cr, c);
  cairo_set_line_width(cr, width);
  for (const std::vector<drawing::Vec2>& line : lines) {
    if (line.empty()) continue;
    cairo_move_to(cr, line[0].x, line[0].y);
    for (std::size_t i = 1; i < line.size(); ++i) cairo_line_to(cr, line[i].x, line[i].y);
    cairo_stroke(cr);
  }
}

void draw_path(cairo_t* cr, const Picture& p) {
  cairo_save(cr);
  cairo_rectangle(cr, p.left, p.top, p.right - p.left, p.bottom - p.top);
  cairo_clip(cr);
  if (!p.stock_edges.empty()) {
    const double dash[] = {6, 4};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_set_line_width(cr, 1);
    cairo_set_source_rgb(cr, 0.45, 0.45, 0.45);
    for (const auto& e : p.stock_edges) cairo_move_to(cr, e[0].x, e[0].y), cairo_line_to(cr, e[1].x, e[1].y);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
  }
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  draw_lines(cr, p.outline, kOutlineColour, 1.3);  // under the path: the tool runs along it a radius inside
  // Stream order, later moves over earlier ones, then the entries over everything: in the top view a ramp lies
  // on its loop and would vanish under the lap cut after it.
  for (bool entries : {false, true})
    for (const Stroke& s : p.strokes) {
      if ((s.kind == MoveKind::kPlunge) != entries) continue;
      colour(cr, kind_colour(s.kind), s.kind == MoveKind::kRapid ? 0.85 : 1);  // rapids a little lighter than cuts
      cairo_set_line_width(cr, s.kind == MoveKind::kRapid ? 0.9 : entries ? 1.6 : 1.1);
      cairo_move_to(cr, s.points[0].x, s.points[0].y);
      for (std::size_t i = 1; i < s.points.size(); ++i) cairo_line_to(cr, s.points[i].x, s.points[i].y);
      cairo_stroke(cr);
    }
  draw_lines(cr, p.not_cut, kNotCutColour, 2.2);  // over the path: no path lies inside them, but one may pass by
  cairo_restore(cr);
}

// What each colour means, in a machinist's words; the outline rows only when the picture has them.
void draw_legend(cairo_t* cr, const Picture& p) {
  std::vector<std::pair<Colour, const char*>> rows{{kind_colour(MoveKind::kCut), "cut (at feed, in material)"},
                                                    {kind_colour(MoveKind::kRapid), "rapid (G0, above the stock)"},
                                                    {kind_colour(MoveKind::kPlunge), "entry (ramp, helix), on top"}};
  if (!p.outline.empty()) rows.push_back({kOutlineColour, "part outline (the drawing)"});
  if (!p.not_cut.empty()) rows.push_back({kNotCutColour, "not cut: no tool could enter"});
  const double w = 230, h = 10 + 20.0 * rows.size(), x = p.right - w - 10, y = p.top + 10;
  cairo_set_source_rgba(cr, 1, 1, 1, 0.9);
  cairo_rectangle(cr, x, y, w, h);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.5, 0.5, 0.5);
  cairo_set_line_width(cr, 1);
  cairo_stroke(cr);
  cairo_set_font_size(cr, 12);
  int row = 0;
  for (const auto& [ink, meaning] : rows) {
    const double ly = y + 14 + 20 * row++;
    colour(cr, ink);
    cairo_set_line_width(cr, 3);
    cairo_move_to(cr, x + 10, ly), cairo_line_to(cr, x + 40, ly), cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    text_at(cr, meaning, x + 50, ly, 0, 0.5);
  }
}

// cairo and fontconfig keep font caches for the life of the process; freed at exit, so leak checkers (the ASan
// test runs) see only real leaks.
void release_font_caches_at_exit() {
  static const bool registered = [] {
    return std::atexit([] {
      cairo_debug_reset_static_data();
      FcFini();
    }) == 0;
  }();
  (void)registered;
}

void draw(cairo_t* cr, const Picture& p) {
  release_font_caches_at_exit();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  draw_axes(cr, p);
  draw_path(cr, p);
  draw_legend(cr, p);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  cairo_set_font_size(cr, 16);
  text_at(cr, p.title, p.left, 12, 0, 0);
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 13);
  text_at(cr, p.subtitle, p.left, 36, 0, 0);
}

// The PNG's palette: white blended towards each colour the drawing uses (16 steps), and the path colours
// blended into each other; antialiased line art maps onto it with no visible loss, at one byte per pixel.
std::vector<Colour> plot_palette() {
  const std::vector<Colour> inks{kind_colour(MoveKind::kCut), kind_colour(MoveKind::kRapid), kind_colour(MoveKind::kPlunge),
                                 {0, 0, 0}, {115, 115, 115}, kOutlineColour, kNotCutColour};
  std::vector<Colour> palette{{255, 255, 255}};
  const auto mix = [](Colour a, Colour b, double t) {
    return Colour{int(std::lround(a.r + t * (b.r - a.r))), int(std::lround(a.g + t * (b.g - a.g))), int(std::lround(a.b + t * (b.b - a.b)))};
  };
  for (Colour ink : inks)
    for (int k = 1; k <= 16; ++k) palette.push_back(mix({255, 255, 255}, ink, k / 16.0));
  for (std::size_t a = 0; a < 3; ++a)
    for (std::size_t b = a + 1; b < 3; ++b)
      for (int k = 1; k < 8; ++k) palette.push_back(mix(inks[a], inks[b], k / 8.0));
  return palette;
}

// Writes the RGB24 surface as an 8-bit palette PNG (zlib level 9) through libpng.
void write_palette_png(cairo_surface_t* surface, const std::string& path) {
  cairo_surface_flush(surface);
  const int w = cairo_image_surface_get_width(surface), h = cairo_image_surface_get_height(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  const unsigned char* data = cairo_image_surface_get_data(surface);
  const std::vector<Colour> palette = plot_palette();
  std::unordered_map<std::uint32_t, png_byte> nearest;
  std::vector<png_byte> indices(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::size_t>(y) * stride);
    for (int x = 0; x < w; ++x) {
      const std::uint32_t rgb = row[x] & 0xFFFFFF;
      auto [it, fresh] = nearest.try_emplace(rgb, 0);
      if (fresh) {
        const int r = rgb >> 16, g = (rgb >> 8) & 0xFF, b = rgb & 0xFF;
        int best = 1 << 30;
        for (std::size_t k = 0; k < palette.size(); ++k) {
          const int d = (r - palette[k].r) * (r - palette[k].r) + (g - palette[k].g) * (g - palette[k].g) + (b - palette[k].b) * (b - palette[k].b);
          if (d < best) best = d, it->second = static_cast<png_byte>(k);
        }
      }
      indices[static_cast<std::size_t>(y) * w + x] = it->second;
    }
  }
  std::unique_ptr<FILE, decltype(&std::fclose)> file(std::fopen(path.c_str(), "wb"), std::fclose);
  if (!file) throw std::runtime_error(path + ": cannot open for writing: " + std::strerror(errno));
  std::vector<png_color> plte;  // before setjmp: nothing with a destructor is made after it
  for (Colour c : palette) plte.push_back({png_byte(c.r), png_byte(c.g), png_byte(c.b)});
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error(path + ": cannot write the PNG");
  }
  png_init_io(png, file.get());
  png_set_compression_level(png, 9);
  png_set_IHDR(png, info, w, h, 8, PNG_COLOR_TYPE_PALETTE, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_PLTE(png, info, plte.data(), static_cast<int>(plte.size()));
  png_write_info(png, info);
  for (int y = 0; y < h; ++y) png_write_row(png, indices.data() + static_cast<std::size_t>(y) * w);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fflush(file.get()) != 0 || std::ferror(file.get())) throw std::runtime_error(path + ": write failed: " + std::strerror(errno));
}

// Cairo writes SVG and PDF through this rather than opening the file itself, which would lose why it failed.
cairo_status_t write_to_file(void* file, const unsigned char* data, unsigned int length) {
  return std::fwrite(data, 1, length, static_cast<FILE*>(file)) == length ? CAIRO_STATUS_SUCCESS : CAIRO_STATUS_WRITE_ERROR;
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

void render(const Picture& picture, const std::string& path) {
  using Surface = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;
  const bool png = ends_with(path, ".png");
  const bool svg = ends_with(path, ".svg"), pdf = ends_with(path, ".pdf");
  if (!png && !svg && !pdf) throw std::runtime_error(path + ": the plot's file name must end in .png, .svg or .pdf");
  std::unique_ptr<FILE, decltype(&std::fclose)> file(png ? nullptr : std::fopen(path.c_str(), "wb"), std::fclose);
  if (!png && !file) throw std::runtime_error(path + ": cannot open for writing: " + std::strerror(errno));
  Surface surface(nullptr, cairo_surface_destroy);  // destroyed before the file closes
  if (png)
    surface.reset(cairo_image_surface_create(CAIRO_FORMAT_RGB24, picture.width, picture.height));
  else if (svg)
    surface.reset(cairo_svg_surface_create_for_stream(write_to_file, file.get(), picture.width, picture.height));
  else
    surface.reset(cairo_pdf_surface_create_for_stream(write_to_file, file.get(), picture.width, picture.height));
  {
    std::unique_ptr<cairo_t, decltype(&cairo_destroy)> cr(cairo_create(surface.get()), cairo_destroy);
    draw(cr.get(), picture);
    if (cairo_status(cr.get()) != CAIRO_STATUS_SUCCESS)
      throw std::runtime_error(path + ": " + cairo_status_to_string(cairo_status(cr.get())));
  }
  if (png) return write_palette_png(surface.get(), path);
  cairo_surface_finish(surface.get());  // writes the SVG / PDF file
  const cairo_status_t status = cairo_surface_status(surface.get());
  const bool flushed = std::fflush(file.get()) == 0;
  if (status == CAIRO_STATUS_WRITE_ERROR || !flushed) throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
  if (status != CAIRO_STATUS_SUCCESS) throw std::runtime_error(path + ": cannot write: " + cairo_status_to_string(status));
}

}  // namespace vepro::output
