// SVG import: parse, flatten finely, scale to size, flip y, resample at constant arc length, round to counts.
#include "svg_import.h"

#include "polyline.h"
#include "svg_path.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <ostream>
#include <stdexcept>
#include <string>

namespace vepro::cases {
namespace {

// Flattening tolerance relative to the drawing's extent: 1e-7 keeps the chord error far below any sensible
// step (0.02 µm on a 200 mm drawing) while bounding the polyline sizes.
constexpr double kRelativeTolerance = 1e-7;

struct Box {
  double min_x = std::numeric_limits<double>::infinity(), min_y = min_x;
  double max_x = -min_x, max_y = -min_x;
  void add(Vec2 p) {
    min_x = std::min(min_x, p.x), max_x = std::max(max_x, p.x);
    min_y = std::min(min_y, p.y), max_y = std::max(max_y, p.y);
  }
  double extent() const { return std::max(max_x - min_x, max_y - min_y); }
};

// Bounds every point a segment can reach, so the flattening tolerance can be set before flattening.
void add_control_box(Box& box, const Segment& segment) {
  if (const auto* l = std::get_if<LineSegment>(&segment)) {
    box.add(l->from), box.add(l->to);
  } else if (const auto* c = std::get_if<CubicSegment>(&segment)) {
    box.add(c->p0), box.add(c->p1), box.add(c->p2), box.add(c->p3);
  } else {
    const auto& a = std::get<ArcSegment>(segment);
    const double r = std::max(a.rx, a.ry);
    box.add(a.centre - Vec2{r, r}), box.add(a.centre + Vec2{r, r});
  }
}

void validate(const ImportOptions& o) {
  if (!(o.size_mm > 0) || !(o.counts_per_mm > 0) || !(o.step_um > 0))
    throw std::invalid_argument("--size, --cpm and --step must be positive");
  if (o.size_mm * o.counts_per_mm > std::numeric_limits<std::int32_t>::max())
    throw std::invalid_argument("--size times --cpm exceeds the 32-bit count range");
  if (o.step_um / 1000 * o.counts_per_mm < 1)
    throw std::invalid_argument("--step is smaller than one count: consecutive samples would coincide");
}

struct DrawnSubpath {
  Polyline line;
  bool closed;
  std::size_t document_offset;
};

}  // namespace

std::vector<BaseSet> import_svg(std::string_view svg, const ImportOptions& options) {
  validate(options);
  std::vector<DrawnSubpath> drawn;
  Box control;
  std::vector<std::pair<Subpath, std::size_t>> subpaths;
  for (const PathElement& element : find_paths(svg)) {
    std::vector<Subpath> parsed;
    try {
      parsed = parse_path_data(element.d);
    } catch (const PathSyntaxError& e) {
      throw SvgError(position_of(svg, element.d_offset + e.offset), std::string("path data: ") + e.what());
    }
    for (Subpath& s : parsed) {
      for (const Segment& segment : s.segments) add_control_box(control, segment);
      const std::size_t offset = element.d_offset + s.offset;
      subpaths.emplace_back(std::move(s), offset);
    }
  }
  if (subpaths.empty() || !(control.extent() > 0))
    throw SvgError(position_of(svg, 0), "the drawing has no extent: its paths draw nothing");

  Box drawing;
  for (const auto& [subpath, offset] : subpaths) {
    DrawnSubpath d{flatten(subpath, control.extent() * kRelativeTolerance), subpath.closed, offset};
    for (Vec2 p : d.line) drawing.add(p);
    drawn.push_back(std::move(d));
  }
  if (!(drawing.extent() > 0)) throw SvgError(position_of(svg, 0), "the drawing has no extent");

  const double mm_per_unit = options.size_mm / drawing.extent();
  const double step_mm = options.step_um / 1000;
  std::size_t total_points = 0;
  std::vector<std::size_t> counts;
  for (DrawnSubpath& d : drawn) {
    for (Vec2& p : d.line) p = {(p.x - drawing.min_x) * mm_per_unit, (drawing.max_y - p.y) * mm_per_unit};
    const double subpath_length = length(d.line);
    if (!(subpath_length > 0)) throw SvgError(position_of(svg, d.document_offset), "subpath has zero length");
    // Compared in floating point first so an absurd length cannot overflow the count.
    const bool too_many = subpath_length / step_mm > static_cast<double>(options.max_points);
    const std::size_t count = too_many ? options.max_points + 1 : point_count_for_step(subpath_length, step_mm, d.closed);
    total_points += count;
    if (total_points > options.max_points)
      throw SvgError(position_of(svg, d.document_offset),
                     "sampling would exceed " + std::to_string(options.max_points) + " points: increase --step");
    counts.push_back(count);
  }

  std::vector<BaseSet> sets;
  for (std::size_t i = 0; i < drawn.size(); ++i) {
    BaseSet set{{}, drawn[i].closed};
    for (Vec2 p : resample(drawn[i].line, counts[i], drawn[i].closed))
      set.points.push_back({static_cast<std::int32_t>(std::lround(p.x * options.counts_per_mm)),
                            static_cast<std::int32_t>(std::lround(p.y * options.counts_per_mm))});
    sets.push_back(std::move(set));
  }
  return sets;
}

void write_base_csv(std::ostream& out, const std::vector<BaseSet>& sets) {
  out << "set,x,y\n";
  for (std::size_t i = 0; i < sets.size(); ++i) {
    for (const CountPoint& p : sets[i].points) out << i << ',' << p.x << ',' << p.y << '\n';
    if (sets[i].closed && !sets[i].points.empty())
      out << i << ',' << sets[i].points.front().x << ',' << sets[i].points.front().y << '\n';
  }
}

}  // namespace vepro::cases
