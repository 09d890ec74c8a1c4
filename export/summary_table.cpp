// Formatting and reading the Table 5-10 style size summary.
#include "summary_table.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <set>
#include <sstream>
#include <stdexcept>

namespace vepro::output {
namespace {

std::string thousands(std::uint64_t value) {
  std::string digits = std::to_string(value), out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return out;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  std::string field;
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

}  // namespace

double image_to_stream_ratio(const SizeRow& row) {
  if (row.stream_bytes == 0) return 0;
  return static_cast<double>(row.image_bytes.value_or(row.compressed_base_bytes)) / static_cast<double>(row.stream_bytes);
}

std::string format_size_table(const std::vector<SizeRow>& rows) {
  std::vector<std::pair<std::string, std::vector<std::string>>> lines = {
      {"Description", {}},
      {"Number of commands in base curve", {}},
      {"Size of original base curve (bytes)", {}},
      {"Size of compressed (ΔY10) base curve (bytes)", {}},
      {"Number of commands in tool trajectory", {}},
      {"Size of original tool trajectory (bytes)", {}},
  };
  const bool any_image = std::any_of(rows.begin(), rows.end(), [](const SizeRow& r) { return r.image_bytes.has_value(); });
  const bool any_zstd = std::any_of(rows.begin(), rows.end(), [](const SizeRow& r) { return r.zstd_bytes.has_value(); });
  if (any_zstd) lines.push_back({"Size of tool trajectory by zstd -19 (bytes)", {}});
  if (any_image) lines.push_back({"Size of VEPRO image (bytes)", {}});
  lines.push_back({"Image-to-stream ratio", {}});
  const auto optional_cell = [](const std::optional<std::uint64_t>& v) { return v ? thousands(*v) : "-"; };
  for (const SizeRow& r : rows) {
    std::size_t i = 0;
    lines[i++].second.push_back(r.name);
    for (std::uint64_t v : {r.base_commands, r.base_bytes, r.compressed_base_bytes, r.stream_commands, r.stream_bytes})
      lines[i++].second.push_back(thousands(v));
    if (any_zstd) lines[i++].second.push_back(optional_cell(r.zstd_bytes));
    if (any_image) lines[i++].second.push_back(optional_cell(r.image_bytes));
    char ratio[32];
    std::snprintf(ratio, sizeof ratio, "%.3f %%", 100 * image_to_stream_ratio(r));
    lines[i].second.push_back(ratio);
  }
  // Column widths in displayed characters (Δ is two bytes in UTF-8).
  const auto width = [](const std::string& s) {
    return static_cast<std::size_t>(std::count_if(s.begin(), s.end(), [](char c) { return (c & 0xC0) != 0x80; }));
  };
  std::size_t label_width = 0;
  for (const auto& line : lines) label_width = std::max(label_width, width(line.first));
  std::vector<std::size_t> column_width(rows.size(), 0);
  for (const auto& line : lines)
    for (std::size_t c = 0; c < line.second.size(); ++c) column_width[c] = std::max(column_width[c], width(line.second[c]));
  std::string out;
  for (const auto& [label, cells] : lines) {
    out += label + std::string(label_width - width(label), ' ');
    for (std::size_t c = 0; c < cells.size(); ++c) out += "  " + std::string(column_width[c] - width(cells[c]), ' ') + cells[c];
    out += '\n';
  }
  return out;
}

std::vector<SizeRow> read_size_rows(std::istream& in) {
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error("line 1: empty file, expected a header");
  const auto header = split(line);
  const std::vector<std::string> required{"case", "base_commands", "base_bytes", "compressed_bytes",
                                          "stream_commands", "stream_bytes"};
  const std::vector<std::string> optional{"image_bytes", "zstd_bytes"};
  const auto is_optional = [&](const std::string& name) {
    return std::find(optional.begin(), optional.end(), name) != optional.end();
  };
  const bool header_ok =
      header.size() >= required.size() && std::equal(required.begin(), required.end(), header.begin()) &&
      std::all_of(header.begin() + static_cast<std::ptrdiff_t>(required.size()), header.end(), is_optional) &&
      std::set<std::string>(header.begin(), header.end()).size() == header.size();
  if (!header_ok)
    throw std::runtime_error("line 1: header must be case,base_commands,base_bytes,compressed_bytes,stream_commands,"
                             "stream_bytes, then optionally image_bytes and zstd_bytes (once each)");
  std::vector<SizeRow> rows;
  for (std::size_t number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const auto fields = split(line);
    if (fields.size() != header.size())
      throw std::runtime_error("line " + std::to_string(number) + ": expected " + std::to_string(header.size()) + " fields");
    std::vector<std::uint64_t> values;
    for (std::size_t i = 1; i < fields.size(); ++i) {
      std::uint64_t v = 0;
      const auto r = std::from_chars(fields[i].data(), fields[i].data() + fields[i].size(), v);
      if (r.ec != std::errc() || r.ptr != fields[i].data() + fields[i].size())
        throw std::runtime_error("line " + std::to_string(number) + ": " + header[i] + " '" + fields[i] +
                                 "' is not a non-negative integer");
      values.push_back(v);
    }
    SizeRow row{fields[0], values[0], values[1], values[2], values[3], values[4], std::nullopt, std::nullopt};
    for (std::size_t i = required.size(); i < header.size(); ++i)
      (header[i] == "image_bytes" ? row.image_bytes : row.zstd_bytes) = values[i - 1];
    rows.push_back(row);
  }
  return rows;
}

}  // namespace vepro::output
