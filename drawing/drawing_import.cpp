// Drawing import by content: format detection, SVGZ inflation with zlib, and the DXF path (read, chain, then the
// SVG importer's region and sampling stages on the outlines as one even-odd filled shape).
#include "drawing_import.h"

#include "dxf_chain.h"
#include "dxf_reader.h"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace vepro::drawing {
namespace {

constexpr std::size_t kMaxInflated = 256u << 20;

std::string_view skip_space(std::string_view s) {
  if (s.substr(0, 3) == "\xEF\xBB\xBF") s.remove_prefix(3);
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r' || s.front() == '\n')) s.remove_prefix(1);
  return s;
}

// The next line without its end and surrounding blanks; advances `s`.
std::string_view next_line(std::string_view& s) {
  const std::size_t end = std::min(s.find('\n'), s.size());
  std::string_view line = s.substr(0, end);
  s.remove_prefix(std::min(end + 1, s.size()));
  while (!line.empty() && (line.front() == ' ' || line.front() == '\t')) line.remove_prefix(1);
  while (!line.empty() && (line.back() == ' ' || line.back() == '\t' || line.back() == '\r')) line.remove_suffix(1);
  return line;
}

std::string fixed(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

// DXF outlines as shapes of straight segments in millimetres: the closed ones in one even-odd filled shape (so
// outlines inside outlines alternate material and hole, whatever their direction), the open ones in a second,
// stroke-only shape when centrelines are asked for.
SvgDrawing shapes_of(const std::vector<DxfChain>& chains, Strokes strokes, const WarningSink& warn) {
  SvgDrawing drawing;
  Shape closed, open;
  closed.element = "DXF closed outlines";
  closed.paint.fill_rule = FillRule::evenodd;
  closed.paint.stroke = strokes == Strokes::centerline;
  open.element = "DXF open outlines";
  open.paint.fill = false;
  open.paint.stroke = true;
  std::size_t open_count = 0;
  for (const DxfChain& chain : chains) {
    Subpath subpath;
    for (std::size_t i = 1; i < chain.line.size(); ++i) subpath.segments.push_back(LineSegment{chain.line[i - 1], chain.line[i]});
    if (chain.closed && chain.line.size() >= 3) {
      subpath.segments.push_back(LineSegment{chain.line.back(), chain.line.front()});
      subpath.closed = true;
      if (closed.subpaths.empty()) closed.where = chain.sources.front().where;
      closed.subpaths.push_back(std::move(subpath));
      continue;
    }
    ++open_count;
    if (warn) {
      const DxfSource& first = chain.sources.front();
      const Vec2 a = chain.line.front(), b = chain.line.back();
      std::string what = chain.sources.size() == 1 ? first.describe() : first.describe() + " and " +
                         std::to_string(chain.sources.size() - 1) + " more entities joined to it";
      warn({first.where, what + (chain.sources.size() == 1 ? " forms" : " form") + " an open outline from (" + fixed(a.x) + ", " + fixed(a.y) + ") to (" + fixed(b.x) +
                             ", " + fixed(b.y) + ") mm, ends " + fixed(std::hypot(a.x - b.x, a.y - b.y)) + " mm apart: " +
                             (strokes == Strokes::centerline ? "kept as an open centreline" : "not part of the region")});
    }
    if (strokes == Strokes::centerline) {
      if (open.subpaths.empty()) open.where = chain.sources.front().where;
      open.subpaths.push_back(std::move(subpath));
    }
  }
  if (!closed.subpaths.empty()) drawing.shapes.push_back(std::move(closed));
  if (!open.subpaths.empty()) drawing.shapes.push_back(std::move(open));
  if (drawing.shapes.empty()) {
    const SourcePosition where = chains.empty() ? SourcePosition{} : chains.front().sources.front().where;
    throw SvgError(where, chains.empty() ? "the DXF drawing has no visible LINE, ARC, CIRCLE, ELLIPSE, polyline or SPLINE in model space"
                                         : std::to_string(open_count) + " open outline" + (open_count == 1 ? "" : "s") +
                                               " and no closed one: nothing encloses an area (see --strokes centerline)");
  }
  return drawing;
}

double extent_of(const DxfDrawing& d) {
  double lo_x = std::numeric_limits<double>::infinity(), lo_y = lo_x, hi_x = -lo_x, hi_y = -lo_x;
  for (const DxfPiece& piece : d.pieces)
    for (Vec2 p : piece.line) lo_x = std::min(lo_x, p.x), hi_x = std::max(hi_x, p.x), lo_y = std::min(lo_y, p.y), hi_y = std::max(hi_y, p.y);
  return hi_x >= lo_x ? std::max(hi_x - lo_x, hi_y - lo_y) : 0;
}

}  // namespace

DrawingFormat detect_format(std::string_view bytes) {
  if (bytes.size() >= 2 && static_cast<unsigned char>(bytes[0]) == 0x1f && static_cast<unsigned char>(bytes[1]) == 0x8b)
    return DrawingFormat::svgz;
  if (bytes.substr(0, 18) == "AutoCAD Binary DXF") return DrawingFormat::binary_dxf;
  std::string_view rest = skip_space(bytes);
  if (!rest.empty() && rest.front() == '<') return DrawingFormat::svg;
  // ASCII DXF: pairs of lines, a group code and its value; comments (999) may come before the first SECTION.
  for (int pair = 0; pair < 64 && !rest.empty(); ++pair) {
    const std::string_view code = next_line(rest), value = next_line(rest);
    if (code == "999") continue;
    return code == "0" && value == "SECTION" ? DrawingFormat::dxf : DrawingFormat::unknown;
  }
  return DrawingFormat::unknown;
}

const char* format_name(DrawingFormat format) {
  switch (format) {
    case DrawingFormat::svg: return "SVG";
    case DrawingFormat::svgz: return "SVGZ";
    case DrawingFormat::dxf: return "DXF";
    case DrawingFormat::binary_dxf: return "binary DXF";
    case DrawingFormat::unknown: return "unknown";
  }
  return "unknown";
}

std::string gunzip(std::string_view bytes, std::size_t max_bytes) {
  z_stream z{};
  if (inflateInit2(&z, 15 + 32) != Z_OK) throw SvgError({}, "SVGZ: zlib cannot start inflating");  // 32: gzip header
  std::string out;
  char buffer[1 << 16];
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
  z.avail_in = static_cast<uInt>(std::min<std::size_t>(bytes.size(), std::numeric_limits<uInt>::max()));
  int rc = Z_OK;
  while (rc != Z_STREAM_END) {
    z.next_out = reinterpret_cast<Bytef*>(buffer);
    z.avail_out = sizeof buffer;
    rc = inflate(&z, Z_NO_FLUSH);
    if (rc != Z_OK && rc != Z_STREAM_END) {
      const std::string why = z.msg ? z.msg : rc == Z_BUF_ERROR ? "the stream ends early" : "corrupt data";
      inflateEnd(&z);
      throw SvgError({}, "SVGZ: the gzip stream cannot be inflated: " + why);
    }
    out.append(buffer, sizeof buffer - z.avail_out);
    if (out.size() > max_bytes) {
      inflateEnd(&z);
      throw SvgError({}, "SVGZ: inflates to more than " + std::to_string(max_bytes >> 20) + " MiB");
    }
  }
  inflateEnd(&z);
  return out;
}

std::vector<BaseSet> import_dxf(std::string_view text, const ImportOptions& options) {
  check_import_options(options);
  if (!(options.chain_tolerance_mm >= 0)) throw std::invalid_argument("the chaining tolerance must not be negative");
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // a UTF-8 byte-order mark, as some editors save
  double scale = options.scale > 0 ? options.scale : 1;
  if (options.size_mm > 0) {
    // The scale follows from the extent: a first, coarse and silent reading measures it (its chords lie inside
    // the curves, so the scale is at least the final one and the tolerance only finer).
    DxfReadOptions probe;
    probe.tolerance_mm = 1e-3;
    const double extent = extent_of(read_dxf(text, probe));
    if (extent > 0) scale = options.size_mm / extent;
  }
  DxfReadOptions read;
  read.warn = options.warn;
  read.tolerance_mm = flattening_tolerance_mm(options, scale);
  DxfDrawing drawing = read_dxf(text, read);
  const std::vector<DxfChain> chains = chain_pieces(std::move(drawing.pieces), options.chain_tolerance_mm);
  return import_shapes(shapes_of(chains, options.strokes, options.warn), options);
}

std::vector<BaseSet> import_drawing(std::string_view bytes, const ImportOptions& options) {
  switch (detect_format(bytes)) {
    case DrawingFormat::svgz: {
      const std::string svg = gunzip(bytes, kMaxInflated);
      if (detect_format(svg) == DrawingFormat::svgz) throw SvgError({}, "SVGZ: inflates to another gzip stream, not to SVG");
      return import_svg(svg, options);
    }
    case DrawingFormat::binary_dxf:
      throw SvgError({}, "binary DXF is not read: save the drawing as ASCII DXF");
    case DrawingFormat::dxf: return import_dxf(bytes, options);
    case DrawingFormat::svg:
    case DrawingFormat::unknown: break;
  }
  return import_svg(bytes, options);
}

}  // namespace vepro::drawing
