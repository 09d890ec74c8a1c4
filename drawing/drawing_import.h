// Any drawing a job takes, its reader chosen by content: SVG, gzip-compressed SVG (SVGZ) or ASCII DXF.
#pragma once

#include "svg_import.h"

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace vepro::drawing {

enum class DrawingFormat { svg, svgz, dxf, binary_dxf, unknown };

// From the first bytes: gzip's magic 1f 8b; binary DXF's sentinel; an ASCII DXF's first group (code 0 or 999,
// then SECTION or a comment); '<' after any byte-order mark and white space for SVG. Anything else is unknown.
DrawingFormat detect_format(std::string_view bytes);

// The gzip stream inflated (zlib); SvgError for a corrupt stream or one that inflates beyond max_bytes.
std::string gunzip(std::string_view bytes, std::size_t max_bytes);

// A DXF drawing (dxf_reader.h) to base sets, as import_svg does for SVG: the visible entities flattened, loose
// ones chained into outlines (ImportOptions::chain_tolerance_mm), the region the even-odd combination of all
// closed outlines (outers counter-clockwise, islands clockwise). What stays open is reported and, with
// Strokes::centerline, kept as open sets after the region (closed outlines then also give closed centrelines).
// Frame: 1:1 keeps the drawing's world coordinates in millimetres ($INSUNITS), --size as for SVG.
std::vector<BaseSet> import_dxf(std::string_view text, const ImportOptions& options);

// Reads `bytes` with the reader detect_format() chooses; unknown content goes to the SVG reader, whose error says
// what it found. SVGZ inflates to at most 256 MiB.
std::vector<BaseSet> import_drawing(std::string_view bytes, const ImportOptions& options);

// "SVG", "SVGZ", "DXF", ... for messages.
const char* format_name(DrawingFormat format);

}  // namespace vepro::drawing
