// Step 2: raw offset loops with adaptive corner arcs (3-23..3-30), which sides are needed, and dead segments.
#include "cycles.h"
#include "stages.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace vepro::amobs::detail {

namespace {

class RawBuilder {
 public:
  // With `tree`, an arc wholly closer than `reach` to the base is replaced by its chord: at a large radius the
  // arcs at the convex corners of a noisy curve are most of the raw points, and nearly all of them lie inside
  // the swept region.
  RawBuilder(double radius, double sagitta, const SegmentTree* tree = nullptr, double reach = 0)
      : r_(radius), tree_(tree), reach_(reach) {
    // Largest arc step whose chord stays within `sagitta` of the circle; never coarser than 45 degrees.
    step_ = sagitta < r_ ? std::min(std::numbers::pi / 4, 2 * std::acos(1 - sagitta / r_)) : std::numbers::pi / 4;
    cos_step_ = std::cos(step_);
  }

  // Right-hand offset of a cyclic path of m points (consecutive points distinct): point(k) is its k-th point,
  // segment k runs point(k) -> point(k+1) and is labelled side(k); turnaround(k) vertices get cap arcs.
  template <class PointAt, class SideOf, class Turnaround>
  RawLoop loop(int set, std::size_t m, PointAt point, SideOf side, Turnaround turnaround) const {
    RawLoop out{set, {}, {}, -1, {}, {}};
    out.points.reserve(m + m / 2);
    out.sides.reserve(m + m / 2);
    if (m == 1) {
      circle(point(0), side(0), out);
      return out;
    }
    auto segment = [&](std::size_t k, Point& direction, double& length) {
      const Point d = point((k + 1) % m) - point(k);
      length = std::sqrt(dot(d, d));
      direction = (1 / length) * d;
    };
    Point d_in, d_out;
    double len_in, len_out;
    segment(m - 1, d_in, len_in);
    for (std::size_t k = 0; k < m; ++k) {
      segment(k, d_out, len_out);
      const std::size_t prev = (k + m - 1) % m;
      corner(point(k), d_in, d_out, std::min(len_in, len_out), side(prev), side(k),
             turnaround(k) ? Side::kCap : side(k), out);
      d_in = d_out, len_in = len_out;
    }
    // Equal neighbours would be zero-length segments; they carry no geometry.
    std::size_t w = 0;
    for (std::size_t i = 0; i < out.points.size(); ++i)
      if (w == 0 || !(out.points[i] == out.points[w - 1])) out.points[w] = out.points[i], out.sides[w++] = out.sides[i];
    while (w > 1 && out.points[w - 1] == out.points[0]) --w;
    out.points.resize(w);
    out.sides.resize(w);
    return out;
  }

 private:
  // On the grid of the exact predicates (stages.h): 2^-20 counts, far below any tolerance.
  void emit(Point p, Side side, RawLoop& out) const {
    out.points.push_back(snapped(p));
    out.sides.push_back(side);
  }

  void circle(Point c, Side side, RawLoop& out) const {
    const int n = std::max(8, static_cast<int>(std::ceil(2 * std::numbers::pi / step_)));
    for (int i = 0; i < n; ++i) {
      const double a = 2 * std::numbers::pi * i / n;  // counter-clockwise keeps the base point on the left
      emit({c.x + r_ * std::cos(a), c.y + r_ * std::sin(a)}, side, out);
    }
  }

  // The offset points at one base point p between incoming direction d_in and outgoing d_out (unit vectors);
  // `shorter` is the length of the shorter of the two segments.
  void corner(Point p, Point d_in, Point d_out, double shorter, Side in_side, Side out_side, Side arc_side,
              RawLoop& out) const {
    const Point n_in = right_normal(d_in), n_out = right_normal(d_out);
    const double turn_sin = cross(d_in, d_out), turn_cos = dot(d_in, d_out);
    const bool reversal = std::abs(turn_sin) <= 1e-12 && turn_cos < 0;
    if (turn_sin >= 0 || reversal) {
      // Left turn: the right side is convex and gets an arc around p (3-23..3-29); a turn within one arc step
      // is one point on the bisector, the middle of the arc (3-30).
      if (!reversal && turn_cos >= cos_step_) {
        emit(p + r_ * unit(n_in + n_out), in_side, out);
        return;
      }
      const double theta = reversal ? std::numbers::pi : std::atan2(turn_sin, turn_cos);
      const int steps = static_cast<int>(std::ceil(theta / step_));
      const Arc arc{p, n_in, r_, theta, steps, in_side, out_side, arc_side};
      emit(arc.at(0), in_side, out);
      // A half turn (an open set's cap) is kept whole: its middle lies beyond the set's end.
      if (reversal) {
        for (int i = 1; i <= steps; ++i) emit(arc.at(i), arc.side(i), out);
      } else {
        arc_points(arc, 0, steps, out);
      }
    } else if (1 + turn_cos > 0 && r_ * -turn_sin <= (1 + turn_cos) * shorter / 2) {
      // Right turn: the two offset lines meet at the miter point (r tan(θ/2) from p along both), which trims
      // both locally. Used only within the first half of both segments, so the raw curve never runs backwards
      // along an offset line: pieces beyond a segment's end would be farther than r from it and look valid.
      // (tan(θ/2) = -sin / (1 + cos) is compared multiplied out: at a near reversal the dot product of two unit
      // vectors can round below -1, and the quotient's sign then let a miter 170,000 counts away through; fuzz
      // input in tests/amobs/fuzz_regression_test.cpp, NearReversalOfATracedSliver.)
      emit(p + (r_ / (1 + turn_cos)) * (n_in + n_out), in_side, out);
    } else if (turn_cos >= 0) {
      // A turn of up to 90 degrees whose miter lies beyond half a segment (the radius exceeds the radius of
      // curvature there): stop both offset lines at half the shorter segment and join them. On dense curves the
      // raw curve then follows the offsets of the segment middles smoothly through the swallowtail, which gives
      // one self-intersection instead of a zigzag with one per base point.
      const double half = shorter / 2;
      emit(p + r_ * n_in - half * d_in, in_side, out);
      emit(p + r_ * n_out + half * d_out, out_side, out);
    } else {
      // A sharp right turn: the chord between the two offset points lies within r of p and is trimmed
      // globally like any other interference.
      emit(p + r_ * n_in, in_side, out);
      emit(p + r_ * n_out, out_side, out);
    }
  }

  // A corner arc around p: `steps` equal steps through angle theta, counter-clockwise from p + r n_in.
  struct Arc {
    Point p, n_in;
    double r, theta;
    int steps;
    Side in_side, out_side, arc_side;
    Point direction(double i) const {
      const double a = theta * i / steps, c = std::cos(a), s = std::sin(a);
      return {n_in.x * c - n_in.y * s, n_in.x * s + n_in.y * c};
    }
    Point at(int i) const { return p + r * direction(i); }
    Side side(int i) const { return i == 0 ? in_side : i == steps ? out_side : arc_side; }
  };

  // The arc's points after point `from` up to point `to`, emitted lazily: a stretch wholly closer than the
  // reach to the base can hold no boundary point and becomes its chord. Every point of a stretch, and of its
  // chord, lies within r·(its angle)/2 of the stretch's middle, so one distance query decides it; a stretch
  // that is not wholly inside is halved while it has kSplit steps or more. At a large radius the arcs at the
  // corners of a dense or staircase curve are most of the raw points (a traced bitmap at r = -2 mm: 5,156 raw
  // points for 202 base points), and nearly all of them lie inside the swept region.
  void arc_points(const Arc& arc, int from, int to, RawLoop& out) const {
    constexpr int kSplit = 16;  // shorter arcs (every arc at small radii) are not worth more queries
    const double half_width = arc.r * arc.theta * (to - from) / arc.steps / 2;
    if (tree_ && to - from >= 2 && reach_ > half_width &&
        tree_->any_within(arc.p + arc.r * arc.direction(0.5 * (from + to)), reach_ - half_width, witness_)) {
      emit(arc.at(to), arc.side(to), out);
      return;
    }
    if (tree_ && to - from >= kSplit) {
      const int middle = (from + to) / 2;
      arc_points(arc, from, middle, out);
      arc_points(arc, middle, to, out);
      return;
    }
    for (int i = from + 1; i <= to; ++i) emit(arc.at(i), arc.side(i), out);
  }

  double r_, step_, cos_step_;
  const SegmentTree* tree_;
  double reach_;
  mutable std::uint32_t witness_ = SegmentTree::kNoWitness;  // of the last arc found inside: likely the next's
};

// Raw loops that coincide exactly overlap without proper crossings, which the CCO cannot resolve (the pieces
// between touching vertices link arbitrarily: a hole lost or doubled, and seconds on nine copies). They arise
// from different sets that share their offsets: a one-point open set on a drilled hole, a two-point open set
// on a slot, an open path and its reverse when neither turns (a straight line given both ways). One copy is
// kept, a closed set's first (its curve is whole, so the material test sees it), and takes the other's sides
// as its twin: each point then stands for whichever of the two sets keeps it, and a curve both keep is output
// once, for the closed (else the first) set.
void merge_coincident(std::vector<RawLoop>& loops) {
  const std::vector<std::uint64_t> prints = fingerprints(
      loops.size(), [&](std::size_t l) -> const std::vector<Point>& { return loops[l].points; },
      [](std::size_t) { return true; });
  std::vector<std::size_t> order;
  for (std::size_t l = 0; l < loops.size(); ++l)
    if (loops[l].sides[0] == Side::kClosed) order.push_back(l);
  for (std::size_t l = 0; l < loops.size(); ++l)
    if (loops[l].sides[0] != Side::kClosed) order.push_back(l);
  constexpr std::size_t kUnknown = ~std::size_t{0};
  std::vector<std::size_t> start(loops.size(), kUnknown);  // least rotations, of compared loops only
  auto start_of = [&](std::size_t l) {
    if (start[l] == kUnknown) start[l] = least_rotation(loops[l].points);
    return start[l];
  };
  const std::vector<int> twin = first_equal(prints, order, [&](std::size_t a, std::size_t b) {
    return loops[a].points.size() == loops[b].points.size() &&
           same_rotation(loops[a].points, start_of(a), loops[b].points, start_of(b));
  });
  for (std::size_t l = 0; l < loops.size(); ++l) {
    if (twin[l] < 0) continue;
    RawLoop& kept = loops[static_cast<std::size_t>(twin[l])];
    // A third set with the same raw loop would repeat one of the two (exact duplicates are gone).
    if (kept.twin >= 0) continue;
    const std::size_t n = kept.points.size(), shift = start_of(l) + n - start_of(twin[l]);
    kept.twin = loops[l].set;
    for (std::size_t v = 0; v < n; ++v) kept.twin_sides.push_back(loops[l].sides[(v + shift) % n]);
  }
  std::size_t w = 0;
  for (std::size_t l = 0; l < loops.size(); ++l)
    if (twin[l] < 0 && w++ != l) loops[w - 1] = std::move(loops[l]);
  loops.resize(w);
}


}  // namespace

std::vector<RawLoop> raw_loops(const std::vector<BaseSet>& sets, const std::vector<Sides>& sides, double radius,
                               double sagitta, const SegmentTree& tree, double reach) {
  const RawBuilder builder(radius, sagitta, &tree, reach);
  std::vector<RawLoop> loops;
  for (std::size_t s = 0; s < sets.size(); ++s) {
    const std::vector<Point>& p = sets[s].points;
    const std::size_t n = p.size();
    const int set = static_cast<int>(s);
    auto closed_side = [](std::size_t) { return Side::kClosed; };
    auto no_turnaround = [](std::size_t) { return false; };
    if (sets[s].closed) {
      // Both sides of a closed set: which one is material is decided later, per linked curve.
      if (sides[s] & kRightSide)
        loops.push_back(builder.loop(set, n, [&](std::size_t k) { return p[k]; }, closed_side, no_turnaround));
      if ((sides[s] & kLeftSide) && n >= 3 && !collinear(p))
        loops.push_back(builder.loop(set, n, [&](std::size_t k) { return p[n - 1 - k]; }, closed_side, no_turnaround));
    } else if (n == 1) {
      loops.push_back(builder.loop(set, 1, [&](std::size_t) { return p[0]; }, [](std::size_t) { return Side::kCap; },
                                   no_turnaround));
    } else {
      // An open set is walked there and back (2n - 2 points): its right side forward, its left side on the way
      // back, with a cap around each end.
      loops.push_back(builder.loop(
          set, 2 * n - 2, [&](std::size_t k) { return k < n ? p[k] : p[2 * n - 2 - k]; },
          [&](std::size_t k) { return k + 1 < n ? Side::kRight : Side::kLeft; },
          [&](std::size_t k) { return k == 0 || k == n - 1; }));
    }
  }
  std::erase_if(loops, [](const RawLoop& l) { return l.points.size() < 3; });
  merge_coincident(loops);
  return loops;
}

// Raw segments that cannot hold a boundary point: every point of one lies within half its length of its middle,
// so when the base comes closer than the reach less that to the middle, the whole segment is inside the swept
// region. At large radii most of a folded raw loop is such, and its crossings were most of the work (a heart
// at r = -30 mm: k crossings growing with r); they are decided here with one query each and not intersected.
void mark_dead(std::vector<RawLoop>& loops, const SegmentTree& tree, double reach) {
  for (RawLoop& loop : loops) {
    const std::size_t n = loop.points.size();
    loop.dead.assign(n, 0);
    std::uint32_t witness = SegmentTree::kNoWitness;  // neighbouring segments are mostly cleared by the same base
    for (std::size_t k = 0; k < n; ++k) {
      const Point a = loop.points[k], b = loop.points[k + 1 < n ? k + 1 : 0];
      const double half = std::sqrt(dot(b - a, b - a)) / 2;
      loop.dead[k] = half < reach && tree.any_within(0.5 * (a + b), reach - half, witness);
    }
  }
}

namespace {

struct Box {
  Point lo, hi;
};
Box box_of(const std::vector<Point>& pts) {
  Box b{pts[0], pts[0]};
  for (Point p : pts)
    b.lo = {std::min(b.lo.x, p.x), std::min(b.lo.y, p.y)}, b.hi = {std::max(b.hi.x, p.x), std::max(b.hi.y, p.y)};
  return b;
}

// Could an offset of open set `open` at distance r come within r of `closed`? Only where the two sets' bounding
// boxes lie within 2r of each other.
bool within_two_radii(const BaseSet& open, const BaseSet& closed, double r) {
  const Box a = box_of(open.points), b = box_of(closed.points);
  return a.lo.x - 2 * r <= b.hi.x && b.lo.x <= a.hi.x + 2 * r && a.lo.y - 2 * r <= b.hi.y && b.lo.y <= a.hi.y + 2 * r;
}

// A closed set that crosses neither itself nor another closed set has the material region on one side all
// along, and only the raw loop on the requested side can yield curves on that side (a valid offset point is
// reached from its base point without crossing a base curve). Skipping the other halves the work. An open
// set's offsets, though, also run on the other side of M, where the closed set's other raw loop is what trims
// them (a path passing 15 counts outside a quadrilateral at r = -37 kept a corner there): a closed set that
// an open set's offsets can reach keeps both sides.
}  // namespace

std::vector<Sides> sides_needed(const std::vector<BaseSet>& sets, const SegmentGrid& grid, double radius) {
  std::vector<RawLoop> closed;
  std::vector<std::size_t> index;
  for (std::size_t s = 0; s < sets.size(); ++s)
    if (sets[s].closed && sets[s].points.size() >= 3 && !collinear(sets[s].points)) {
      closed.push_back({static_cast<int>(s), sets[s].points, {}, -1, {}, {}});
      index.push_back(s);
    }
  std::vector<bool> crossed(closed.size(), false);
  for (const Event& e : intersections(closed)) crossed[e.port[0].loop] = crossed[e.port[1].loop] = true;
  std::vector<Sides> sides(sets.size(), kBothSides);
  for (std::size_t c = 0; c < closed.size(); ++c) {
    const BaseSet& set = sets[index[c]];
    const bool reached_by_open = std::any_of(sets.begin(), sets.end(), [&](const BaseSet& other) {
      return !other.closed && other.points.size() >= 2 && within_two_radii(other, set, std::abs(radius));
    });
    if (crossed[c] || reached_by_open || set.touches) continue;
    // Material lies left of the set when its inside (counter-clockwise) or its outside (clockwise) is
    // material, which the other sets decide by parity at any of its points.
    // (The middle of its first edge: a vertex may be shared with another set, which would make the ray cast
    // count that set's edges through it by chance.)
    const Point probe = 0.5 * (set.points[0] + set.points[1]);
    const bool left_is_material =
        (signed_area(set.points) > 0) != grid.inside(probe, static_cast<std::int32_t>(index[c]));
    sides[index[c]] = left_is_material == (radius < 0) ? kLeftSide : kRightSide;
  }
  return sides;
}

}  // namespace vepro::amobs::detail
