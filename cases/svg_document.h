// A minimal SVG reader: finds the drawn <path> elements and their d attributes, with line:col positions.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace vepro::cases {

struct SourcePosition {
  std::size_t line = 1, column = 1;  // 1-based; columns count bytes
};

// Malformed or unsupported SVG, at a position in the document.
struct SvgError : std::runtime_error {
  SvgError(SourcePosition where, const std::string& what) : std::runtime_error(what), where(where) {}
  SourcePosition where;
};

struct PathElement {
  std::string_view d;         // the attribute value, verbatim (a view into the document text)
  std::size_t d_offset = 0;   // byte offset of the value's first character in the document
};

// Well-formedness is checked (tags nest and close, attributes are quoted, comments/CDATA/PIs end).
// Paths inside <defs>, <clipPath>, <mask>, <marker>, <pattern> and <symbol> are not drawn and are skipped.
// Refused with an SvgError rather than imported wrongly: transform attributes, basic shapes (<rect>, <circle>,
// <ellipse>, <line>, <polyline>, <polygon>), <use>, <text>, <image>, entity references in d, and a document
// without any drawn <path>.
std::vector<PathElement> find_paths(std::string_view svg);

// Line and column of a byte offset in `text`.
SourcePosition position_of(std::string_view text, std::size_t offset);

}  // namespace vepro::cases
