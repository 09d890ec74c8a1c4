// The viewer page: display decimation, the compact data block (base64 of varint deltas) and the embedded three.js
// and viewer script (generated sources, export/CMakeLists.txt).
#include "viewer.h"

#include "peripherals/plc.h"
#include "stream_parts.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string_view>

// Generated at build time from the fetched three (scripts/fetch-web.sh) and export/viewer/.
extern const char kThreeModule[];
extern const std::size_t kThreeModuleSize;
extern const char kViewerScript[];
extern const std::size_t kViewerScriptSize;
extern const char kViewerPage[];
extern const std::size_t kViewerPageSize;

namespace vepro::output {
namespace {

std::string base64(std::string_view bytes) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t n = std::uint32_t(std::uint8_t(bytes[i])) << 16 |
                            (i + 1 < bytes.size() ? std::uint32_t(std::uint8_t(bytes[i + 1])) << 8 : 0) |
                            (i + 2 < bytes.size() ? std::uint32_t(std::uint8_t(bytes[i + 2])) : 0);
    out += digits[n >> 18], out += digits[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? digits[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? digits[n & 63] : '=';
  }
  return out;
}

// Deltas of `stride` interleaved values (the first `stride` against 0) as zigzag LEB128 varints, in base64: the
// path's steps are small, so most take one byte.
std::string delta_base64(const std::vector<std::int64_t>& values, std::size_t stride) {
  std::string bytes;
  bytes.reserve(values.size() * 2);
  for (std::size_t i = 0; i < values.size(); ++i) {
    const std::int64_t d = values[i] - (i >= stride ? values[i - stride] : 0);
    std::uint64_t u = d < 0 ? (static_cast<std::uint64_t>(-(d + 1)) << 1) | 1 : static_cast<std::uint64_t>(d) << 1;
    for (; u >= 0x80; u >>= 7) bytes += static_cast<char>(0x80 | (u & 0x7F));
    bytes += static_cast<char>(u);
  }
  return base64(bytes);
}

// A JSON string; '<' escaped so no "</script>" can end the data block.
std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') out += '\\', out += char(c);
    else if (c < 0x20 || c == '<') {
      char e[8];
      std::snprintf(e, sizeof e, "\\u%04x", c);
      out += e;
    } else out += char(c);
  }
  return out + "\"";
}

std::string html_text(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
  return out;
}

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", v);
  return text;
}

void replace(std::string& page, const std::string& marker, const std::string& text) {
  const std::size_t at = page.find(marker);
  if (at == std::string::npos) throw std::logic_error("viewer page template has no " + marker);
  page.replace(at, marker.size(), text);
}

}  // namespace

Decimated decimate_for_display(const std::vector<StreamPoint>& stream, std::size_t max_vertices) {
  Decimated d;
  if (stream.empty()) return d;
  const StreamParts parts = split_parts(stream);
  const std::vector<MoveKind> kinds = move_kinds(stream);
  std::vector<bool> must(stream.size(), false);
  must.front() = must.back() = true;
  for (std::size_t i = 1; i + 1 < stream.size(); ++i)
    if (kinds[i] != kinds[i + 1] || parts.run_of[i] != parts.run_of[i + 1]) must[i] = true;
  float lo[3] = {stream[0].x, stream[0].y, stream[0].z}, hi[3] = {lo[0], lo[1], lo[2]};
  for (const StreamPoint& p : stream) {
    const float at[3] = {p.x, p.y, p.z};
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], at[k]), hi[k] = std::max(hi[k], at[k]);
  }
  const double diagonal = std::hypot(double(hi[0]) - lo[0], double(hi[1]) - lo[1], double(hi[2]) - lo[2]);
  for (double tolerance = stream.size() <= max_vertices ? 0 : std::max(diagonal / 20000, 1.0);; tolerance *= 2) {
    d.kept.clear();
    d.tolerance = tolerance;
    std::size_t last = 0;
    for (std::size_t i = 0; i < stream.size(); ++i) {
      const double far = std::hypot(double(stream[i].x) - stream[last].x, double(stream[i].y) - stream[last].y,
                                    double(stream[i].z) - stream[last].z);
      if (i == 0 || must[i] || far >= tolerance) d.kept.push_back(i), last = i;
    }
    if (d.kept.size() <= max_vertices || tolerance > diagonal) return d;
  }
}

void write_viewer(std::ostream& out, const std::vector<StreamPoint>& stream, const ViewerOptions& options) {
  if (stream.size() < 2) throw std::invalid_argument("needs at least two setpoints to show a move");
  const StreamParts parts = split_parts(stream);
  const StreamFigures figures = measure(stream, options.counts_per_mm);
  const Decimated d = decimate_for_display(stream, options.max_vertices);
  const std::vector<MoveKind> kinds = move_kinds(stream);

  std::vector<std::int64_t> index, xyz, run;
  std::string kind_bytes;
  for (std::size_t i : d.kept) {
    index.push_back(static_cast<std::int64_t>(i));
    const StreamPoint& p = stream[i];
    xyz.push_back(std::llround(p.x)), xyz.push_back(std::llround(p.y)), xyz.push_back(std::llround(p.z));
    kind_bytes += static_cast<char>(kinds[i]);
    run.push_back(parts.run_of[i]);
  }
  std::ostringstream json;
  json << "{\"title\":" << json_string(options.title) << ",\"setpoints\":" << stream.size()
       << ",\"countsPerMm\":" << number(options.counts_per_mm) << ",\"toleranceCounts\":" << number(d.tolerance)
       << ",\"figures\":{\"cuttingMm\":" << number(figures.cutting_mm) << ",\"rapidMm\":" << number(figures.rapid_mm) << "}";
  // The moves the page draws as entries, counted over the whole stream: the browser test compares its entries object.
  json << ",\"entrySetpoints\":" << std::count(kinds.begin() + 1, kinds.end(), MoveKind::kPlunge);
  // The extent of all that is drawn, the path and the base curves: the camera frames it.
  double lo[3] = {stream[0].x, stream[0].y, stream[0].z}, hi[3] = {lo[0], lo[1], lo[2]};
  const auto extend = [&](double x, double y, double z) {
    const double at[3] = {x, y, z};
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], at[k]), hi[k] = std::max(hi[k], at[k]);
  };
  for (const StreamPoint& p : stream) extend(p.x, p.y, p.z);
  for (const auto* curves : {&options.base, &options.not_cut})
    for (const auto& curve : *curves)
      for (const auto& p : curve) extend(std::round(p[0]), std::round(p[1]), std::round(p[2]));
  json << ",\"bbox\":[" << number(lo[0]) << ',' << number(lo[1]) << ',' << number(lo[2]) << ',' << number(hi[0]) << ','
       << number(hi[1]) << ',' << number(hi[2]) << "]";
  json << ",\"index\":\"" << delta_base64(index, 1) << "\",\"xyz\":\"" << delta_base64(xyz, 3) << "\",\"kind\":\""
       << base64(kind_bytes) << "\",\"pass\":\"" << delta_base64(run, 1) << "\"";
  json << ",\"passes\":[";
  for (std::size_t n = 0; n < parts.runs.size(); ++n)
    json << (n ? "," : "") << '[' << parts.runs[n].first << ',' << parts.runs[n].last << ',' << parts.runs[n].level << ']';
  json << "],\"levels\":[";
  for (std::size_t n = 0; n < parts.level_z.size(); ++n) json << (n ? "," : "") << number(parts.level_z[n]);
  // PLC words where they change, and what each word means.
  json << "],\"plc\":[";
  std::map<std::uint32_t, std::string> words;
  for (std::size_t i = 0; i < stream.size(); ++i) {
    if (i > 0 && stream[i].plc == stream[i - 1].plc) continue;
    json << (i ? "," : "") << '[' << i << ',' << stream[i].plc << ']';
    words[stream[i].plc] = periph::describe_plc(periph::decode_plc(stream[i].plc));
  }
  json << "],\"plcText\":{";
  bool first = true;
  for (const auto& [word, text] : words) json << (first ? "" : ",") << '"' << word << "\":" << json_string(text), first = false;
  json << "}";
  const auto curves = [&](const char* name, const std::vector<std::vector<std::array<double, 3>>>& list) {
    json << ",\"" << name << "\":[";
    for (std::size_t c = 0; c < list.size(); ++c) {
      std::vector<std::int64_t> points;
      for (const auto& p : list[c])
        for (double v : p) points.push_back(std::llround(v));
      json << (c ? "," : "") << '"' << delta_base64(points, 3) << '"';
    }
    json << "]";
  };
  curves("base", options.base);
  curves("notCut", options.not_cut);
  json << "}";

  std::string page(kViewerPage, kViewerPageSize);
  replace(page, "@TITLE@", html_text(options.title.empty() ? "VEPRO tool path" : options.title + ": VEPRO tool path"));
  replace(page, "@THREE@", base64(std::string_view(kThreeModule, kThreeModuleSize)));
  replace(page, "@DATA@", json.str());
  replace(page, "@VIEWER@", std::string(kViewerScript, kViewerScriptSize));
  out << page;
}

std::vector<std::vector<std::array<double, 3>>> read_base_curves(std::istream& in, double z) {
  std::string line;
  if (!std::getline(in, line)) throw std::invalid_argument("base.csv: empty, expected a header set,x,y or set,x,z");
  const auto header = split_csv_row(line);
  if (header.size() != 3 || header[0] != "set" || header[1] != "x" || (header[2] != "y" && header[2] != "z"))
    throw std::invalid_argument("base.csv:1: expected the header set,x,y or set,x,z");
  const bool xz = header[2] == "z";
  std::vector<std::vector<std::array<double, 3>>> curves;
  long set = -1;
  for (std::size_t number = 2; std::getline(in, line); ++number) {
    if (line.empty() || line == "\r") continue;
    const auto f = split_csv_row(line);
    double v[3];
    bool ok = f.size() == 3;
    for (int k = 0; ok && k < 3; ++k) {
      const std::string field(f[k]);
      char* end = nullptr;
      v[k] = std::strtod(field.c_str(), &end);
      ok = !field.empty() && *end == 0 && std::isfinite(v[k]);
    }
    if (!ok) throw std::invalid_argument("base.csv:" + std::to_string(number) + ": expected three numbers set,x," + std::string(header[2]));
    if (curves.empty() || long(v[0]) != set) curves.emplace_back(), set = long(v[0]);
    curves.back().push_back(xz ? std::array<double, 3>{v[1], 0, v[2]} : std::array<double, 3>{v[1], v[2], z});
  }
  return curves;
}

}  // namespace vepro::output
