// Profile planning: offsets of the outlines, their orientation, lead arcs, tabs and the levels' Z along the path.
#include "profile_plan.h"

#include "vm/vector_unit.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace vepro::jobs {
namespace {

using Loop = std::vector<CountPoint>;

double area2(const Loop& loop) {
  double a = 0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const CountPoint& p = loop[i];
    const CountPoint& q = loop[(i + 1) % loop.size()];
    a += double(p.x) * q.y - double(q.x) * p.y;
  }
  return a;
}

// How many other closed sets hold the set's first point: even for an outer contour, odd for a hole.
int nesting(const std::vector<BaseSet>& sets, std::size_t k) {
  int depth = 0;
  for (std::size_t j = 0; j < sets.size(); ++j)
    if (j != k && sets[j].closed && inside(sets[j], sets[k].points.front().x, sets[k].points.front().y)) ++depth;
  return depth;
}

double turn_degrees(const CountPoint& a, const CountPoint& b, const CountPoint& c) {
  const double ux = double(b.x) - a.x, uy = double(b.y) - a.y, vx = double(c.x) - b.x, vy = double(c.y) - b.y;
  return std::abs(std::atan2(ux * vy - uy * vx, ux * vx + uy * vy)) * 180 / std::numbers::pi;
}

// Cumulative length at each vertex (size n + 1: the last is the loop's length).
std::vector<double> lengths(const Loop& loop) {
  std::vector<double> s{0};
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const CountPoint& p = loop[i];
    const CountPoint& q = loop[(i + 1) % loop.size()];
    s.push_back(s.back() + std::hypot(double(q.x) - p.x, double(q.y) - p.y));
  }
  return s;
}

// The path's turn at each vertex, degrees.
std::vector<double> vertex_turns(const Loop& loop) {
  std::vector<double> turns;
  const std::size_t n = loop.size();
  for (std::size_t i = 0; i < n; ++i) turns.push_back(turn_degrees(loop[(i + n - 1) % n], loop[i], loop[(i + 1) % n]));
  return turns;
}

// The loop restarted at the middle of its longest edge (a new vertex there), so the lead arcs meet it where
// it is straight, away from corners.
Loop start_at_lead_point(const Loop& loop) {
  const std::vector<double> s = lengths(loop);
  double at = 0, best = -1;
  for (std::size_t k = 0; k + 1 < s.size(); ++k)
    if (s[k + 1] - s[k] > best) best = s[k + 1] - s[k], at = (s[k] + s[k + 1]) / 2;
  std::size_t i = std::upper_bound(s.begin(), s.end(), at) - s.begin() - 1;
  i = std::min(i, loop.size() - 1);
  const CountPoint& p = loop[i];
  const CountPoint& q = loop[(i + 1) % loop.size()];
  const double f = s[i + 1] > s[i] ? (at - s[i]) / (s[i + 1] - s[i]) : 0;
  const CountPoint mid{static_cast<std::int32_t>(std::lround(p.x + f * (double(q.x) - p.x))),
                       static_cast<std::int32_t>(std::lround(p.y + f * (double(q.y) - p.y)))};
  Loop out;
  if (!(mid == q)) out.push_back(mid);
  for (std::size_t k = 1; k <= loop.size(); ++k) {
    const CountPoint& v = loop[(i + k) % loop.size()];
    if (!(v == mid)) out.push_back(v);
  }
  return out;
}

struct LeadArc {
  double cx, cy, radius, tx, ty, nx, ny;  // centre, radius, the loop's tangent at its start and the normal to the waste
  std::array<double, 2> at(double theta) const {
    return {cx + radius * (-std::cos(theta) * nx + std::sin(theta) * tx), cy + radius * (-std::cos(theta) * ny + std::sin(theta) * ty)};
  }
};

// The circle distance between positions along a loop of length `total`.
double along(double a, double b, double total) {
  const double d = std::fmod(std::abs(a - b), total);
  return std::min(d, total - d);
}

}  // namespace

ProfilePlan plan_profile(const std::vector<BaseSet>& sets, const ProfileOptions& o) {
  auto bad = [](const std::string& what) { throw std::invalid_argument(what); };
  if (!(o.tool_diameter > 0)) bad("--tool-diameter must be a positive number of mm");
  if (!(o.depth > 0)) bad("--depth must be a positive number of mm");
  if (o.tabs < 0) bad("--tabs must be 0 or more");
  const double cpm = o.counts_per_mm, r = o.tool_diameter / 2 * cpm;
  ProfilePlan plan;
  plan.tab_height = o.tab_height > 0 ? o.tab_height : std::min(o.depth / 3, 1.5);
  plan.tab_width = o.tab_width > 0 ? o.tab_width : o.tool_diameter;
  if (o.tabs > 0 && !(plan.tab_height < o.depth))
    bad("--tab-height " + std::to_string(plan.tab_height) + " must be below --depth (the tab stands on the final depth)");
  const auto top = static_cast<std::int32_t>(std::lround(o.stock_top * cpm));
  const auto bottom = static_cast<std::int32_t>(std::lround((o.stock_top - o.depth) * cpm));
  const double step = o.step_down > 0 ? o.step_down : o.depth;
  const int count = static_cast<int>(std::ceil(o.depth / step - 1e-9));
  for (int k = 1; k <= count; ++k) plan.levels.push_back(k == count ? bottom : static_cast<std::int32_t>(std::lround((o.stock_top - k * step) * cpm)));
  plan.tab_z = o.tabs > 0 ? bottom + static_cast<std::int32_t>(std::lround(plan.tab_height * cpm)) : bottom - 1;
  plan.safe_z = static_cast<std::int32_t>(std::lround((std::isnan(o.safe_z) ? o.stock_top + 5 : o.safe_z) * cpm));
  plan.clearance_z = static_cast<std::int32_t>(std::lround((o.stock_top + o.clearance) * cpm));
  const double slope = std::tan(o.ramp_degrees * std::numbers::pi / 180);
  const double lead = std::max(o.lead_radius * cpm, r);
  const double half_flat = (plan.tab_width * cpm + 2 * r) / 2;  // the tool centre's flat run over a tab's top
  const double tab_half = half_flat + plan.tab_height * cpm / kTabSideSlope;

  std::vector<std::size_t> closed;
  for (std::size_t k = 0; k < sets.size(); ++k)
    if (sets[k].closed && sets[k].points.size() >= 3) closed.push_back(k);
  if (closed.empty()) bad("no closed outline to profile (open paths are engraved: vepro engrave)");

  // The region the tool centre may cut in: the waste, for the check's walls.
  std::vector<BaseSet> outlines;
  for (std::size_t k : closed) outlines.push_back(sets[k]);
  const Box box = bounding_box(outlines);
  if (o.side == Side::kInside) plan.walls = outlines;
  if (o.side == Side::kOutside) {
    const double m = 4 * (r + lead) + 5 * cpm;
    BaseSet frame;
    frame.closed = true;
    const auto lx = static_cast<std::int32_t>(box.min_x - m), ly = static_cast<std::int32_t>(box.min_y - m);
    const auto hx = static_cast<std::int32_t>(box.max_x + m), hy = static_cast<std::int32_t>(box.max_y + m);
    frame.points = {{lx, ly}, {hx, ly}, {hx, hy}, {lx, hy}};
    plan.walls.push_back(frame);
    plan.walls.insert(plan.walls.end(), outlines.begin(), outlines.end());
  }
  const Walls walls(plan.walls, r);

  // Each outline's loops, the deepest nested first (holes before the contour around them: the part stays held).
  struct Candidate {
    ProfileLoop loop;
    int depth;
  };
  std::vector<Candidate> candidates;
  // The outlines oriented as a region (outer contours counter-clockwise, holes clockwise) and offset together,
  // so two outlines nearer than the tool diameter give one loop around both, as GCO offsets a pocket's region.
  std::vector<BaseSet> region;
  std::vector<int> depths;
  for (std::size_t k : closed) {
    BaseSet set = sets[k];
    const int depth = nesting(sets, k);
    if ((area2(set.points) > 0) != (depth % 2 == 0)) std::reverse(set.points.begin(), set.points.end());
    region.push_back(std::move(set)), depths.push_back(depth);
  }
  std::vector<Loop> loops;
  std::vector<bool> kept_inside;
  if (o.side == Side::kOn) {
    for (std::size_t k = 0; k < region.size(); ++k) loops.push_back(region[k].points), kept_inside.push_back(depths[k] % 2 == 0);
  } else {
    std::vector<std::int32_t> xs, ys;
    std::vector<std::uint32_t> starts;
    for (const BaseSet& set : region) {
      starts.push_back(static_cast<std::uint32_t>(xs.size()));
      for (const CountPoint& p : set.points) xs.push_back(p.x), ys.push_back(p.y);
      xs.push_back(set.points.front().x), ys.push_back(set.points.front().y);
    }
    periph::Curve c;
    c.set_axis(1, xs, starts);
    c.set_axis(2, ys, starts);
    const auto rr = static_cast<std::int32_t>(std::lround(r));
    double own = 0;
    for (const BaseSet& set : region) own += area2(set.points);
    // GCO's sign for a side is taken from the engine itself: the offset that grows the region has the larger area.
    auto pieces = [](const periph::Curve& out) {
      std::vector<Loop> result;
      for (std::size_t k = 0; k < out.piece_count(); ++k) {
        auto [begin, end] = out.piece(k);
        Loop loop;
        for (std::size_t i = begin; i < end; ++i) {
          const CountPoint p{out.axis(1)[i], out.axis(2)[i]};
          if (loop.empty() || !(loop.back() == p)) loop.push_back(p);
        }
        if (loop.size() > 1 && loop.front() == loop.back()) loop.pop_back();
        if (loop.size() >= 3) result.push_back(std::move(loop));
      }
      return result;
    };
    std::vector<Loop> plus = pieces(vm::offset_curves(c, rr));
    double ap = 0;
    for (const Loop& l : plus) ap += area2(l);
    const bool grow = o.side == Side::kOutside;
    loops = (ap > own) == grow ? plus : pieces(vm::offset_curves(c, -rr));
    // An offset loop turning like an outer contour encloses filled material; the kept material is the unfilled
    // side for an outside profile, the filled side's complement (the drawing's unfilled area) for an inside one.
    for (const Loop& l : loops) kept_inside.push_back((area2(l) > 0) == grow);
    if (loops.empty()) bad("every outline is too small for the " + std::to_string(o.tool_diameter) + " mm tool: nothing to cut");
  }
  for (std::size_t k = 0; k < loops.size(); ++k) {
    Loop loop = loops[k];
    ProfileLoop p;
    p.outline = k;
    p.kept_inside = kept_inside[k];
    const bool ccw = area2(loop) > 0;
    // Climb with the spindle clockwise: the kept material on the right of travel.
    const bool want_ccw = (o.direction == Direction::kClimb) != p.kept_inside;
    if (ccw != want_ccw) std::reverse(loop.begin(), loop.end());
    p.path = start_at_lead_point(loop);
    int depth = 0;  // loops inside other loops first: holes before the contour around them, so the part stays held
    for (std::size_t j = 0; j < loops.size(); ++j) {
      BaseSet other;
      other.closed = true, other.points = loops[j];
      if (j != k && inside(other, loops[k].front().x, loops[k].front().y)) ++depth;
    }
    candidates.push_back({std::move(p), depth});
  }
  std::stable_sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) { return a.depth > b.depth; });
  // Nearest next within each nesting depth, from the start position (the drawing's lower left corner).
  plan.x0 = static_cast<std::int32_t>(box.min_x), plan.y0 = static_cast<std::int32_t>(box.min_y);
  double at_x = plan.x0, at_y = plan.y0;
  for (std::size_t done = 0; done < candidates.size(); ++done) {
    std::size_t best = done;
    double best_d = INFINITY;
    for (std::size_t k = done; k < candidates.size() && candidates[k].depth == candidates[done].depth; ++k) {
      const CountPoint& p = candidates[k].loop.path.front();
      const double d = std::hypot(p.x - at_x, p.y - at_y);
      if (d < best_d) best_d = d, best = k;
    }
    std::swap(candidates[done], candidates[best]);
    at_x = candidates[done].loop.path.front().x, at_y = candidates[done].loop.path.front().y;
  }

  for (Candidate& c : candidates) {
    ProfileLoop& loop = c.loop;
    const Loop& q = loop.path;
    const std::vector<double> s = lengths(q);
    const double total = s.back();
    // The lead arcs: tangent at the loop's start, on the waste side, the largest of lead, lead/2, ... that keeps
    // the tool radius from every wall (for --side on: the given radius).
    const double tx0 = double(q[1].x) - q[0].x, ty0 = double(q[1].y) - q[0].y, tl = std::hypot(tx0, ty0);
    const double tx = tx0 / tl, ty = ty0 / tl;
    // The waste lies outside a loop that keeps its inside; left of travel for a counter-clockwise loop is inside.
    const bool ccw = area2(q) > 0;
    const bool waste_left = ccw != loop.kept_inside;
    const double nx = waste_left ? -ty : ty, ny = waste_left ? tx : -tx;
    LeadArc arc{0, 0, 0, tx, ty, nx, ny};
    for (double radius = lead; radius >= r - 1; radius /= 2) {
      arc.radius = radius, arc.cx = q[0].x + radius * nx, arc.cy = q[0].y + radius * ny;
      bool clear = true;
      if (!walls.empty())
        for (int i = 0; i <= 32 && clear; ++i) {
          const double theta = std::numbers::pi / 2 * (i / 16.0 - 1);
          const auto p = arc.at(theta);
          clear = walls.inside(p[0], p[1]) && walls.clearance(p[0], p[1], r) >= r - 10;
        }
      if (clear) {
        loop.lead_radius = radius;
        break;
      }
    }
    if (loop.lead_radius == 0) {
      std::ostringstream note;
      note << "loop " << loop.outline + 1 << ": no lead arc of at least the tool radius fits on the waste side; the tool ramps in along the loop";
      plan.notes.push_back(note.str());
    }
    // Tabs: evenly spaced, half a spacing from the lead point, each moved (up to a quarter spacing) off corners.
    const double spacing = o.tabs > 0 ? total / o.tabs : 0;
    const bool tabs_fit = o.tabs > 0 && 2 * tab_half + loop.lead_radius * 2 <= spacing;
    if (o.tabs > 0 && !tabs_fit) {
      std::ostringstream why;
      why << "loop " << loop.outline + 1 << ": " << o.tabs << " tabs of " << plan.tab_width << " mm (with the tool and the tab sides, "
          << 2 * tab_half / cpm << " mm of path each) do not fit its " << total / cpm << " mm loop";
      // The part itself must stay held; a hole's slug (the waste inside a loop that keeps its outside) may come loose.
      if (loop.kept_inside) bad(why.str() + " (give fewer --tabs or a smaller --tab-width)");
      plan.notes.push_back(why.str() + ": cut without tabs, its slug comes loose on the last level");
    }
    if (tabs_fit) {
      // A tab on a corner: the path turns by more than kProfileCornerDegrees over the tab's length (one sharp
      // vertex, or the many small turns of an arc round an outside corner).
      const std::vector<double> turns = vertex_turns(q);
      auto on_corner = [&](double at) {
        double turn = 0;
        for (std::size_t i = 0; i < q.size(); ++i)
          if (along(s[i], at, total) <= tab_half) turn += turns[i];
        return turn > kProfileCornerDegrees;
      };
      for (int j = 0; j < o.tabs; ++j) {
        const double centre = (j + 0.5) * spacing;
        double chosen = centre;
        bool found = false;
        for (double shift = 0; shift <= spacing / 4 && !found; shift += 0.5 * cpm)
          for (double sign : {1.0, -1.0}) {
            const double c2 = centre + sign * shift;
            if (!on_corner(c2) && along(0, c2, total) > tab_half + loop.lead_radius) {
              chosen = c2, found = true;
              break;
            }
          }
        if (!found) {
          std::ostringstream note;
          note << "loop " << loop.outline + 1 << ": tab " << j + 1 << " stays on a corner (no corner-free place within a quarter spacing)";
          plan.notes.push_back(note.str());
        }
        loop.tab_centres.push_back(std::fmod(chosen + total, total));
      }
    }
    auto tab_z = [&](double at) {
      double z = -INFINITY;
      for (double centre : loop.tab_centres) {
        const double d = along(at, centre, total);
        if (d < tab_half) z = std::max(z, plan.tab_z - std::max(0.0, d - half_flat) * kTabSideSlope);
      }
      return z;
    };

    // The Z schedule along the whole path: from just above the stock down at the ramp slope along the lead-in and
    // the loop to the first level, one whole lap there, down to the next, ...; after the last lap on to the lead point.
    const double arc_length = loop.lead_radius * std::numbers::pi / 2;
    double at = 0, from_z = top + kEntryGap;
    std::vector<double> starts, ends;
    for (std::int32_t z : plan.levels) {
      starts.push_back(at);
      at += (from_z - z) / slope;
      ends.push_back(at);  // the level reached
      at += total;        // one whole lap there
      from_z = z;
    }
    const double cut_end = at;
    const double on_loop = std::fmod(std::max(0.0, cut_end - arc_length), total);
    const double loop_end = on_loop > 1 ? cut_end + (total - on_loop) : cut_end;
    auto z_at = [&](double pos) {
      double z = top + kEntryGap;
      for (std::size_t k = 0; k < plan.levels.size(); ++k) {
        if (pos < starts[k]) break;
        const double before = k == 0 ? top + kEntryGap : plan.levels[k - 1];
        z = pos >= ends[k] ? plan.levels[k] : before - (pos - starts[k]) * slope;
      }
      return z;
    };
    std::vector<std::array<std::int32_t, 3>> piece;
    auto emit = [&](double x, double y, double z) {
      const std::array<std::int32_t, 3> p{static_cast<std::int32_t>(std::lround(x)), static_cast<std::int32_t>(std::lround(y)),
                                          static_cast<std::int32_t>(std::lround(z))};
      // Two samples a count apart round to one XY: one point, at the lower Z, so no descent is straight down.
      if (!piece.empty() && piece.back()[0] == p[0] && piece.back()[1] == p[1]) piece.back()[2] = std::min(piece.back()[2], p[2]);
      else piece.push_back(p);
    };
    const int arc_steps = loop.lead_radius > 0 ? std::max(4, static_cast<int>(std::ceil(arc_length / kProfileSample))) : 0;
    for (int i = 0; i < arc_steps; ++i) {  // the lead-in, up to (not including) the loop's start
      const auto p = arc.at(std::numbers::pi / 2 * (double(i) / arc_steps - 1));
      emit(p[0], p[1], z_at(arc_length * i / arc_steps));
    }
    // The loop, lap after lap, sampled every kProfileSample along each edge.
    for (double pos = arc_length; pos < loop_end + 0.5;) {
      const double lap_at = std::fmod(pos - arc_length, total);
      std::size_t i = std::upper_bound(s.begin(), s.end(), lap_at) - s.begin() - 1;
      i = std::min(i, q.size() - 1);
      const CountPoint& a = q[i];
      const CountPoint& b = q[(i + 1) % q.size()];
      const double f = s[i + 1] > s[i] ? (lap_at - s[i]) / (s[i + 1] - s[i]) : 0;
      emit(a.x + f * (double(b.x) - a.x), a.y + f * (double(b.y) - a.y), std::max(z_at(pos), tab_z(lap_at)));
      const double to_vertex = s[i + 1] - lap_at;
      const double next = to_vertex > 1e-6 ? std::min(kProfileSample, to_vertex) : kProfileSample;
      if (pos < loop_end && pos + next > loop_end) pos = loop_end;
      else if (pos >= loop_end) break;
      else pos += next;
    }
    const double bottom_z = plan.levels.back();
    for (int i = 1; i <= arc_steps; ++i) {  // the lead-out, leaving tangentially on the waste side
      const auto p = arc.at(std::numbers::pi / 2 * double(i) / arc_steps);
      emit(p[0], p[1], bottom_z);
    }
    plan.pieces.push_back(std::move(piece));
    plan.loops.push_back(std::move(loop));
  }
  if (plan.pieces.empty()) bad("no outline is large enough for the tool");
  return plan;
}

}  // namespace vepro::jobs
