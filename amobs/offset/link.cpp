// Steps 4 to 6: pieces between crossings, their validity, their linking into whole curves, and the sides.
#include "stages.h"

#include <algorithm>
#include <array>
#include <optional>
#include <cmath>
#include <tuple>
#include <utility>

namespace vepro::amobs::detail {

namespace {

struct Piece {
  std::uint32_t loop;
  int from_event = -1, from_port = 0;  // -1: the whole loop is one piece
  int to_event = -1, to_port = 0;
  std::uint32_t first_vertex = 0, vertices = 0;  // raw vertices strictly inside the piece
  bool valid = false;
  Point probe{};  // a point of the piece, used for the material test
  int next = -1;  // the piece the boundary continues on
};

struct Cco {
  const std::vector<RawLoop>& loops;
  const std::vector<Event>& events;
  std::vector<Piece> pieces;
  std::vector<std::array<int, 2>> in, out;  // per event and port: the piece arriving / leaving there

  Cco(const std::vector<RawLoop>& l, const std::vector<Event>& e)
      : loops(l), events(e), in(e.size(), {-1, -1}), out(e.size(), {-1, -1}) {
    std::vector<std::vector<std::pair<int, int>>> on_loop(loops.size());  // (event, port)
    for (std::size_t e = 0; e < events.size(); ++e)
      for (int p = 0; p < 2; ++p) on_loop[events[e].port[p].loop].push_back({static_cast<int>(e), p});
    for (std::uint32_t l = 0; l < loops.size(); ++l) {
      auto& ports = on_loop[l];
      const std::uint32_t n = static_cast<std::uint32_t>(loops[l].points.size());
      if (ports.empty()) {
        pieces.push_back({l, -1, 0, -1, 0, 0, n});
        continue;
      }
      // Along the loop: by segment, then t; crossings at one point (t equal but for rounding, a few ulps)
      // by how the shifts move them.
      auto before = [&](const std::pair<int, int>& ea, const std::pair<int, int>& eb) {
        const Port& p = events[ea.first].port[ea.second];
        const Port& q = events[eb.first].port[eb.second];
        if (p.seg != q.seg) return p.seg < q.seg;
        if (std::abs(p.t - q.t) > 1e-12) return p.t < q.t;
        return std::make_tuple(p.dt1, p.dt2, ea.first, ea.second) < std::make_tuple(q.dt1, q.dt2, eb.first, eb.second);
      };
      std::sort(ports.begin(), ports.end(), before);
      for (std::size_t i = 0; i < ports.size(); ++i) {
        const auto [fe, fp] = ports[i];
        const auto [te, tp] = ports[(i + 1) % ports.size()];
        const std::uint32_t s0 = events[fe].port[fp].seg, s1 = events[te].port[tp].seg;
        std::uint32_t count = (s1 + n - s0) % n;
        if (count == 0 && i + 1 == ports.size()) count = n;  // the last piece wraps all the way round
        out[fe][fp] = in[te][tp] = static_cast<int>(pieces.size());
        pieces.push_back({l, fe, fp, te, tp, (s0 + 1) % n, count});
      }
    }
  }

  Point vertex(const Piece& p, std::uint32_t i) const {
    const auto& pts = loops[p.loop].points;
    return pts[(p.first_vertex + i) % pts.size()];
  }

  // A point at fractional position f along the piece's polyline [from, interior vertices..., to].
  Point along(const Piece& p, double f) const {
    auto node = [&](std::uint32_t i) {
      if (p.from_event < 0) return vertex(p, i);
      if (i == 0) return events[p.from_event].at;
      if (i > p.vertices) return events[p.to_event].at;
      return vertex(p, i - 1);
    };
    const std::uint32_t i = static_cast<std::uint32_t>(f);
    const double t = f - i;
    return node(i) + t * (node(i + 1) - node(i));
  }

  // AMOBS' removal of invalid boundary points, applied to samples: a piece is valid or not as a whole, so its
  // middle (and quartiles, by majority) decide.
  // The winding number just right of a piece, at a dyadic point (t = j / 2^k, so the predicates are exact) in
  // the middle of a segment's share of it: crossings lie at its ends, so the point is on no other raw segment
  // but where loops overlap, which the shifts decide. None for a share too short for kMaxDyadic.
  std::optional<int> winding_right(const Piece& p, const WindingIndex& winding) const {
    const std::uint32_t n = static_cast<std::uint32_t>(loops[p.loop].points.size());
    std::uint32_t seg;
    double t0 = 0, t1 = 1;
    if (p.from_event < 0) {
      seg = p.first_vertex;
    } else {
      const Port& from = events[p.from_event].port[p.from_port];
      const Port& to = events[p.to_event].port[p.to_port];
      const std::uint32_t covered = p.vertices + 1;
      // A segment wholly inside the piece when there is one, else the longer share.
      if (covered >= 3) {
        seg = (from.seg + covered / 2) % n;
      } else if (covered == 2) {
        const bool first = 1 - from.t >= to.t;
        seg = first ? from.seg : to.seg;
        (first ? t0 : t1) = first ? from.t : to.t;
      } else {
        seg = from.seg, t0 = from.t, t1 = to.t;
      }
    }
    const double middle = 0.5 * (t0 + t1), room = 0.25 * (t1 - t0);
    for (int k = 1; k <= kMaxDyadic; ++k) {
      const double scale = std::ldexp(1.0, k);
      const std::int64_t j = std::llround(middle * scale);
      if (j > 0 && j < (std::int64_t{1} << k) && std::abs(j / scale - middle) <= room)
        return winding.right_of(p.loop, seg, j, k);
    }
    return std::nullopt;
  }

  void classify(const SegmentTree& grid, double reach, const WindingIndex* winding) {
    std::uint32_t witness = SegmentTree::kNoWitness;  // pieces come in loop order: neighbours share their base
    for (Piece& p : pieces) {
      // A piece over a dead segment (mark_dead) is inside the swept region; its probe is that segment's middle.
      const RawLoop& loop = loops[p.loop];
      const std::uint32_t n = static_cast<std::uint32_t>(loop.points.size());
      const std::uint32_t start = p.from_event < 0 ? p.first_vertex : events[p.from_event].port[p.from_port].seg;
      const std::uint32_t covered = p.from_event < 0 ? p.vertices : p.vertices + 1;
      std::uint32_t dead = n;
      for (std::uint32_t i = 0; i < covered && !loop.dead.empty() && dead == n; ++i)
        if (loop.dead[(start + i) % n]) dead = (start + i) % n;
      if (dead < n) {
        p.valid = false;
        p.probe = 0.5 * (loop.points[dead] + loop.points[(dead + 1) % n]);
        continue;
      }
      const double span = p.from_event < 0 ? p.vertices : p.vertices + 1.0;
      if (winding) {
        // A point of the piece closer than the reach to the base lies inside the grown region by at least
        // min(ε, r/2), far beyond any rounding, and the winding number is the same all along a piece: such a
        // piece is inside without counting (a query that stops at its first hit; counting scans every raw
        // loop's crossing of the ray, hundreds where many sets grow into one another).
        const Point middle = along(p, span / 2);
        if (grid.any_within(middle, reach, witness)) {
          p.valid = false;
          p.probe = middle;
          continue;
        }
        if (const std::optional<int> w = winding_right(p, *winding)) {
          p.valid = *w == 0;
          p.probe = middle;  // for the material test
          continue;
        }
      }
      const int count = p.vertices >= 3 ? 3 : 1;
      int votes = 0;
      for (int q = 1; q <= count; ++q) {
        const Point s = along(p, span * q / (count + 1));
        votes += grid.any_within(s, reach, witness) ? -1 : 1;
        if (q == (count + 1) / 2) p.probe = s;
      }
      // A loop that crosses nothing is a boundary curve only if it is clear all round: it can touch a base
      // set's reach without crossing the other raw loops (a hole's circle inscribed in a slot's outline touches
      // it at two points, which a symmetric circle's quartile probes hit exactly).
      p.valid = p.from_event < 0 ? votes == count : votes > 0;
    }
  }

  // The signed clearance of a piece's middle beyond `reach`, for deciding conflicting evidence at a crossing.
  double clearance(const Piece& p, const SegmentTree& grid, double reach) const {
    return grid.nearest(p.probe) - reach;
  }

  // At a crossing only one pair can be on the boundary: the entering port's incoming piece and the other port's
  // outgoing piece (that keeps the swept region on the left). It is linked when the pair is valid; when its
  // two pieces disagree (a tangential crossing within the tolerance), the clearer one decides.
  void link(const SegmentTree& grid, double reach) {
    for (std::size_t e = 0; e < events.size(); ++e) {
      const int from = in[e][events[e].entering], to = out[e][1 - events[e].entering];
      const bool valid = pieces[from].valid && pieces[to].valid;
      const bool disputed = pieces[from].valid != pieces[to].valid;
      if (valid || (disputed && clearance(pieces[from], grid, reach) + clearance(pieces[to], grid, reach) > 0)) {
        pieces[from].next = to;
      }
    }
    for (std::size_t i = 0; i < pieces.size(); ++i)
      if (pieces[i].from_event < 0 && pieces[i].valid) pieces[i].next = static_cast<int>(i);
  }
};

// A point of a linked curve before the sides are applied.
struct CurvePoint {
  Point at;
  bool keep;
  std::uint64_t key;  // (raw loop, raw vertex) it derives from; an intersection point takes its segment's start
};
std::uint64_t key_of(std::uint32_t loop, std::uint32_t vertex) { return (std::uint64_t{loop} << 32) | vertex; }

struct Candidate {
  int set;
  std::uint64_t key;
  Polyline curve;
  bool reversed = false;  // derives from a set walked backwards (BaseSet::reversed)
};

class Assembler {
 public:
  Assembler(const std::vector<BaseSet>& sets, const std::vector<RawLoop>& loops, const std::vector<Event>& events,
            const SegmentGrid& grid, const SegmentTree& tree, double radius, double tolerance, bool exact)
      : sets_(sets),
        loops_(loops),
        events_(events),
        grid_(grid),
        tree_(tree),
        outside_(radius > 0),
        radius_(std::abs(radius)),
        tolerance_(tolerance),
        exact_(exact) {}

  // One closed boundary curve (a cycle of linked pieces): kept whole, in runs (open sets), or not at all.
  void add(const Cco& cco, const std::vector<int>& cycle) {
    // The material test is the same for the whole curve: it never crosses a base curve.
    bool has_closed = false;
    for (int pi : cycle) has_closed |= has_side(cco.pieces[pi], Side::kClosed);
    inside_ = has_closed && grid_.inside(cco.pieces[cycle.front()].probe);

    std::vector<CurvePoint> pts;
    for (std::size_t c = 0; c < cycle.size(); ++c) {
      const Piece& p = cco.pieces[cycle[c]];
      const auto& loop = loops_[p.loop];
      const std::uint32_t n = static_cast<std::uint32_t>(loop.points.size());
      if (p.from_event >= 0) {
        // A crossing point is kept when either of the segments meeting there is.
        const Port& from = events_[p.from_event].port[p.from_port];
        const Piece& prev = cco.pieces[cycle[(c + cycle.size() - 1) % cycle.size()]];
        const bool keep = segment_keep(from) || segment_keep(events_[prev.to_event].port[prev.to_port]);
        pts.push_back({events_[p.from_event].at, keep, key_of(from.loop, from.seg)});
      }
      for (std::uint32_t i = 0; i < p.vertices; ++i) {
        const std::uint32_t v = (p.first_vertex + i) % n;
        pts.push_back({loop.points[v], keep_side(side_of(key_of(p.loop, v))), key_of(p.loop, v)});
      }
    }
    std::erase_if(pts, [&, prev = Point{NAN, NAN}](const CurvePoint& q) mutable {
      const bool same = q.at == prev;
      prev = q.at;
      return same;
    });
    while (pts.size() > 1 && pts.back().at == pts.front().at) pts.pop_back();
    if (std::all_of(pts.begin(), pts.end(), [](const CurvePoint& q) { return q.keep; })) {
      add_closed(std::move(pts));
      return;
    }
    // Start at a dropped point so that every kept run is contiguous.
    const auto drop = std::find_if(pts.begin(), pts.end(), [](const CurvePoint& q) { return !q.keep; });
    std::rotate(pts.begin(), drop, pts.end());
    for (std::size_t i = 0; i < pts.size();) {
      if (!pts[i].keep) {
        ++i;
        continue;
      }
      std::size_t j = i;
      while (j < pts.size() && pts[j].keep) ++j;
      add_open({pts.begin() + static_cast<std::ptrdiff_t>(i), pts.begin() + static_cast<std::ptrdiff_t>(j)});
      i = j;
    }
  }

  std::vector<Polyline> take() {
    std::sort(candidates_.begin(), candidates_.end(),
              [](const Candidate& a, const Candidate& b) { return std::tie(a.set, a.key) < std::tie(b.set, b.key); });
    // A backwards-walked set's results were ordered along the reversed walk: restore its travel order.
    for (auto run = candidates_.begin(); run != candidates_.end();) {
      auto end = std::find_if(run, candidates_.end(), [&](const Candidate& c) { return c.set != run->set; });
      if (run->reversed) std::reverse(run, end);
      run = end;
    }
    std::vector<Polyline> out;
    for (Candidate& c : candidates_) out.push_back(std::move(c.curve));
    return out;
  }

 private:
  bool has_side(const Piece& p, Side side) const {
    const auto& sides = loops_[p.loop].sides;
    for (std::uint32_t i = 0; i < std::max<std::uint32_t>(p.vertices, 1); ++i)
      if (sides[(p.first_vertex + i) % sides.size()] == side) return true;
    return false;
  }

  bool keep_side(Side s) const {
    switch (s) {
      case Side::kClosed: return inside_ != outside_;
      case Side::kRight: return outside_;
      case Side::kLeft: return !outside_;
      case Side::kCap: return false;
    }
    return false;
  }
  bool segment_keep(const Port& p) const {
    const std::uint32_t n = static_cast<std::uint32_t>(loops_[p.loop].points.size());
    return keep_side(side_of(key_of(p.loop, p.seg))) && keep_side(side_of(key_of(p.loop, (p.seg + 1) % n)));
  }

  // The set and side a raw point stands for: its loop's own, or a merged twin's where only the twin keeps it
  // (a straight path given both ways: each side belongs to the set it is the kept side of; a two-point open
  // set on a slot keeps its inner side where the slot has none).
  std::pair<int, Side> owner(std::uint64_t key) const {
    const RawLoop& loop = loops_[key >> 32];
    const std::uint32_t v = key & 0xffffffffu;
    if (loop.twin >= 0 && !keep_side(loop.sides[v]) && keep_side(loop.twin_sides[v]))
      return {loop.twin, loop.twin_sides[v]};
    return {loop.set, loop.sides[v]};
  }
  int set_of(std::uint64_t key) const { return owner(key).first; }
  Side side_of(std::uint64_t key) const { return owner(key).second; }

  // Open sets' left-side points were generated walking back; they are reversed to follow the travel direction.
  bool mostly_left(const std::vector<CurvePoint>& pts) const {
    std::ptrdiff_t balance = 0;
    for (const CurvePoint& q : pts) balance += side_of(q.key) == Side::kLeft ? 1 : side_of(q.key) == Side::kRight ? -1 : 0;
    return balance > 0;
  }

  // A loop narrower than the tolerance on average (twice its area over its perimeter) whose middle lies closer
  // than |r| to the base holds no tool position: it is a sliver between raw offsets that touch within ε
  // (near-tangential crossings, common at large radii on dense curves), not an offset curve. A genuine small
  // loop (a pocket corner the tool just fits) has its middle at |r| or more and stays.
  bool is_sliver(const std::vector<Point>& curve) const {
    if (2 * std::abs(signed_area(curve)) >= tolerance_ * length_of(curve, true)) return false;
    Point middle{0, 0};
    for (Point q : curve) middle = middle + q;
    return tree_.nearest((1.0 / static_cast<double>(curve.size())) * middle) < radius_;
  }

  static std::uint64_t min_key(const std::vector<CurvePoint>& pts) {
    return std::min_element(pts.begin(), pts.end(), [](const CurvePoint& a, const CurvePoint& b) {
             return a.key < b.key;
           })->key;
  }

  void add_closed(std::vector<CurvePoint> pts) {
    if (pts.size() < 3) return;
    const std::uint64_t key = min_key(pts);
    const int set = set_of(key);
    std::vector<Point> curve;
    curve.reserve(pts.size());
    for (const CurvePoint& q : pts) curve.push_back(q.at);
    if (!exact_ && is_sliver(curve)) return;  // with exact windings every cycle is a boundary curve
    bool reverse;
    if (side_of(key) == Side::kClosed) {
      const double base_area = signed_area(sets_[set].points);
      reverse = (signed_area(curve) < 0) != (base_area < 0);
    } else {
      reverse = mostly_left(pts);
    }
    // Start next to where the base set starts (the first of equally near points), whatever the direction.
    const Point origin = sets_[set].points.front();
    std::size_t start = 0;
    for (std::size_t i = 1; i < curve.size(); ++i)
      if (dot(curve[i] - origin, curve[i] - origin) < dot(curve[start] - origin, curve[start] - origin)) start = i;
    std::rotate(curve.begin(), curve.begin() + static_cast<std::ptrdiff_t>(start), curve.end());
    if (reverse) std::reverse(curve.begin() + 1, curve.end());
    candidates_.push_back({sets_[set].index, key, {std::move(curve), true}});
  }

  void add_open(std::vector<CurvePoint> pts) {
    if (pts.size() < 2) return;
    const std::uint64_t key = min_key(pts);
    std::vector<Point> curve;
    for (const CurvePoint& q : pts) curve.push_back(q.at);
    const BaseSet& base = sets_[set_of(key)];
    if (mostly_left(pts) != base.reversed) std::reverse(curve.begin(), curve.end());
    candidates_.push_back({base.index, key, {std::move(curve), false}, base.reversed});
  }

  const std::vector<BaseSet>& sets_;
  const std::vector<RawLoop>& loops_;
  const std::vector<Event>& events_;
  const SegmentGrid& grid_;
  const SegmentTree& tree_;
  bool outside_;
  double radius_, tolerance_;
  bool exact_;  // the pieces were decided by winding numbers
  bool inside_ = false;
  std::vector<Candidate> candidates_;
};

}  // namespace

std::vector<Polyline> linked_curves(const std::vector<BaseSet>& sets, const std::vector<RawLoop>& loops,
                                    const std::vector<Event>& events, const SegmentGrid& grid,
                                    const SegmentTree& tree, double radius, double tolerance, double reach,
                                    const WindingIndex* winding) {
  Cco cco(loops, events);
  cco.classify(tree, reach, winding);
  cco.link(tree, reach);
  Assembler assembler(sets, loops, events, grid, tree, radius, tolerance, winding != nullptr);
  // Every boundary curve is a cycle of linked pieces. A chain that does not close is discarded: it can only be
  // made of pieces misjudged within the tolerance (the tests compare loop counts with Clipper).
  std::vector<bool> done(cco.pieces.size(), false);
  for (std::size_t start = 0; start < cco.pieces.size(); ++start) {
    if (done[start] || cco.pieces[start].next < 0) continue;
    std::vector<int> chain;
    int at = static_cast<int>(start);
    while (at >= 0 && !done[at]) {
      done[at] = true;
      chain.push_back(at);
      at = cco.pieces[at].next;
    }
    if (at == static_cast<int>(start)) assembler.add(cco, chain);
  }
  return assembler.take();
}

}  // namespace vepro::amobs::detail
