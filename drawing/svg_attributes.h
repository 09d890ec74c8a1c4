// Attribute values of SVG elements: numbers, lengths with units, number lists, transforms, paints, style=.
#pragma once

#include "svg_document.h"

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace vepro::drawing::svg {

// A malformed value: `offset` is the byte offset inside the value where reading stopped.
struct ValueError : std::runtime_error {
  ValueError(std::size_t offset, const std::string& what) : std::runtime_error(what), offset(offset) {}
  std::size_t offset;
};

std::string_view trim(std::string_view s);

double parse_number(std::string_view value);

// A length in user units (px): px or no unit as is, in/cm/mm/pt/pc at 96 px per inch, em at 16 px, ex at 8 px;
// a percentage is of `percent_base`.
double parse_length(std::string_view value, double percent_base);

// The length's unit is a percentage (the caller may need to know the base is missing).
bool is_percentage(std::string_view value);

// Numbers separated by whitespace and/or commas (points, viewBox).
std::vector<double> parse_numbers(std::string_view value);

// The transform attribute: matrix, translate, scale, rotate (with centre), skewX, skewY, in sequence.
Affine parse_transform(std::string_view value);

// False when a fill or stroke paints nothing: none, transparent, or a colour with alpha 0.
bool paints(std::string_view value);

// The declarations of a style= attribute, names and values trimmed; `!important` is dropped.
std::vector<std::pair<std::string_view, std::string_view>> parse_style(std::string_view value);

}  // namespace vepro::drawing::svg
