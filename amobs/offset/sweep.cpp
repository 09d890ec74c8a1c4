// Step 3: crossings of the raw loops, by lexicographically monotone chains swept along x.
#include "stages.h"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace vepro::amobs::detail {

namespace {

struct Chain {
  std::uint32_t loop, first, count;
  std::uint32_t run;  // chains cut from one monotone run cannot cross each other
  bool forward;  // segments run in increasing (x, y) order
  double x0, y0, x1, y1;
};

std::vector<Chain> monotone_chains(const std::vector<RawLoop>& loops) {
  constexpr std::uint32_t kMaxChain = 32;  // short chains keep the bounding boxes tight
  std::vector<Chain> chains;
  std::uint32_t run = 0;
  for (std::uint32_t l = 0; l < loops.size(); ++l) {
    const auto& pts = loops[l].points;
    const std::uint32_t n = static_cast<std::uint32_t>(pts.size());
    const auto& dead = loops[l].dead;
    auto alive = [&](std::uint32_t i) { return dead.empty() || !dead[i]; };
    for (std::uint32_t i = 0; i < n;) {
      if (!alive(i)) {
        ++i;
        continue;
      }
      const bool forward = lex_less(pts[i], pts[(i + 1) % n]);
      if (!chains.empty() && (chains.back().loop != l || chains.back().forward != forward ||
                              chains.back().first + chains.back().count != i))
        ++run;
      Chain c{l, i, 0, run, forward, pts[i].x, pts[i].y, pts[i].x, pts[i].y};
      while (i < n && c.count < kMaxChain && alive(i) && lex_less(pts[i], pts[(i + 1) % n]) == forward) {
        const Point b = pts[(i + 1) % n];
        c.x0 = std::min(c.x0, b.x), c.y0 = std::min(c.y0, b.y), c.x1 = std::max(c.x1, b.x), c.y1 = std::max(c.y1, b.y);
        ++c.count, ++i;
      }
      chains.push_back(c);
    }
  }
  return chains;
}

// Proper crossing of segment ab and segment cd, at ab's parameter ta.t and cd's tc.t; `entering` tells whether
// a lies outside cd's left side. Zero orientations are decided by simulation of simplicity (orientation(), in
// stages.h): every raw vertex is read as shifted by its own multiple of (ε2, ε1), so that crossings through
// shared vertices, vertices on other segments and collinear overlaps (integer base points with symmetric arcs:
// two drill holes one count apart diagonally, translated arcs of one staircase loop) are found exactly where
// the shifted copies cross, consistently for every segment through the same point; `s` are the shifts.
bool crossing(Point a, Point b, Point c, Point d, const std::int64_t (&s)[4], double shift, Port& ta, Port& tc,
              bool& entering) {
  const double o1 = cross(b - a, c - a), o2 = cross(b - a, d - a);
  const double o3 = cross(d - c, a - c), o4 = cross(d - c, b - c);
  bool a_left;
  // Raw points lie on the 2^-20 grid within 2^31 counts, so the differences are exact doubles and each
  // orientation is off by at most 2^-52 times its two products: beyond that its sign is the exact one.
  auto clear = [](double o, Point u, Point v) { return std::abs(o) > 1e-15 * (std::abs(u.x * v.y) + std::abs(u.y * v.x)); };
  const bool in_range = exact_range(a) && exact_range(b) && exact_range(c) && exact_range(d);
  if (in_range && clear(o1, b - a, c - a) && clear(o2, b - a, d - a) && clear(o3, d - c, a - c) &&
      clear(o4, d - c, b - c)) {
    if ((o1 > 0) == (o2 > 0)) return false;
    a_left = o3 > 0;
    if (a_left == (o4 > 0)) return false;
  } else if (in_range) {
    const Fixed fa = fixed(a), fb = fixed(b), fc = fixed(c), fd = fixed(d);
    if (left_exact(fa, s[0], fb, s[1], fc, s[2]) == left_exact(fa, s[0], fb, s[1], fd, s[3])) return false;
    a_left = left_exact(fc, s[2], fd, s[3], fa, s[0]);
    if (a_left == left_exact(fc, s[2], fd, s[3], fb, s[1])) return false;
  } else {
    const double sa = static_cast<double>(s[0]), sb = static_cast<double>(s[1]);
    const double sc = static_cast<double>(s[2]), sd = static_cast<double>(s[3]);
    if (left_rounded(a, sa, b, sb, c, sc) == left_rounded(a, sa, b, sb, d, sd)) return false;
    a_left = left_rounded(c, sc, d, sd, a, sa);
    if (a_left == left_rounded(c, sc, d, sd, b, sb)) return false;
  }
  if (o3 == o4 || o1 == o2) {
    // A collinear overlap that only the shifted copies cross: where their shifts agree along the line (the
    // shifts move both lines the same way, so that is where they meet). c and d sit at uc and ud along ab.
    const Point ab = b - a;
    const double length2 = dot(ab, ab), uc = dot(c - a, ab) / length2, ud = dot(d - a, ab) / length2;
    const double sa = static_cast<double>(s[0]), sb = static_cast<double>(s[1]);
    const double sc = static_cast<double>(s[2]), sd = static_cast<double>(s[3]);
    const double v = (sc - sa - uc * (sb - sa)) / ((ud - uc) * (sb - sa) - (sd - sc));
    ta.t = uc + v * (ud - uc), tc.t = v;
  } else {
    ta.t = o3 / (o3 - o4);
    tc.t = o1 / (o1 - o2);
  }
  ta.t = std::isfinite(ta.t) ? std::clamp(ta.t, 0.0, 1.0) : 0.5;
  tc.t = std::isfinite(tc.t) ? std::clamp(tc.t, 0.0, 1.0) : 0.5;
  // How t moves with ε1 and ε2 under the shifts: t = o3 / (o3 - o4) with o3, o4 linear in them, so
  // dt = (o3 do4 - o4 do3) / (o3 - o4)^2; it orders crossings at the same t (a vertex of one loop on collinear
  // chords of two others, as drill holes in a row give; a loop through one point twice, crossed there).
  const double sa = static_cast<double>(s[0]), sb = static_cast<double>(s[1]);
  const double sc = static_cast<double>(s[2]), sd = static_cast<double>(s[3]);
  auto moves = [](Point p, double sp, Point q, double sq, Point u, double su, Point v, double sv, double ou,
                  double ov, double& d1, double& d2) {
    // u and v against the line pq: o(u) = cross(q - p, u - p), perturbed by the shifts.
    const Point pq = q - p, pu = u - p, pv = v - p;
    const double au = (su - sp) * pq.x - (sq - sp) * pu.x, bu = (sq - sp) * pu.y - (su - sp) * pq.y;
    const double av = (sv - sp) * pq.x - (sq - sp) * pv.x, bv = (sq - sp) * pv.y - (sv - sp) * pq.y;
    const double den = (ou - ov) * (ou - ov);
    if (den > 0) d1 = (ou * av - ov * au) / den, d2 = (ou * bv - ov * bu) / den;
  };
  moves(c, sc, d, sd, a, sa, b, sb, o3, o4, ta.dt1, ta.dt2);
  moves(a, sa, b, sb, c, sc, d, sd, o1, o2, tc.dt1, tc.dt2);
  (void)shift;
  entering = !a_left;
  return true;
}

void chain_pair_crossings(const std::vector<RawLoop>& loops, const Chain& ca, const Chain& cb,
                          std::vector<Event>& events) {
  const auto& pa = loops[ca.loop].points;
  const auto& pb = loops[cb.loop].points;
  const std::uint32_t na = static_cast<std::uint32_t>(pa.size()), nb = static_cast<std::uint32_t>(pb.size());
  auto seg = [](const Chain& c, std::uint32_t k, std::uint32_t n) {
    return (c.first + (c.forward ? k : c.count - 1 - k)) % n;
  };
  auto xlo = [](const std::vector<Point>& p, std::uint32_t s, std::uint32_t n) {
    return std::min(p[s].x, p[(s + 1) % n].x);
  };
  auto xhi = [](const std::vector<Point>& p, std::uint32_t s, std::uint32_t n) {
    return std::max(p[s].x, p[(s + 1) % n].x);
  };
  const bool same_loop = ca.loop == cb.loop;
  const double shift = static_cast<double>(cb.loop) - static_cast<double>(ca.loop);
  std::uint32_t lo = 0;
  for (std::uint32_t ka = 0; ka < ca.count; ++ka) {
    const std::uint32_t sa = seg(ca, ka, na);
    const Point a = pa[sa], b = pa[(sa + 1) % na];
    const double ax0 = std::min(a.x, b.x), ax1 = std::max(a.x, b.x);
    const double ay0 = std::min(a.y, b.y), ay1 = std::max(a.y, b.y);
    while (lo < cb.count && xhi(pb, seg(cb, lo, nb), nb) < ax0) ++lo;
    for (std::uint32_t kb = lo; kb < cb.count; ++kb) {
      const std::uint32_t sb = seg(cb, kb, nb);
      if (xlo(pb, sb, nb) > ax1) break;
      if (same_loop && (sa == sb || (sa + 1) % na == sb || (sb + 1) % na == sa)) continue;
      const Point c = pb[sb], d = pb[(sb + 1) % nb];
      if (std::max(c.y, d.y) < ay0 || std::min(c.y, d.y) > ay1) continue;
      Port ta{ca.loop, sa, 0}, tc{cb.loop, sb, 0};
      bool entering;
      const std::int64_t s[4] = {vertex_shift(ca.loop, sa), vertex_shift(ca.loop, (sa + 1) % na),
                           vertex_shift(cb.loop, sb), vertex_shift(cb.loop, (sb + 1) % nb)};
      if (crossing(a, b, c, d, s, shift, ta, tc, entering))
        events.push_back({a + ta.t * (b - a), {ta, tc}, entering ? 0 : 1});
    }
  }
}

}  // namespace

std::vector<Event> intersections(const std::vector<RawLoop>& loops) {
  std::vector<Chain> chains = monotone_chains(loops);
  std::sort(chains.begin(), chains.end(), [](const Chain& a, const Chain& b) {
    return std::tie(a.x0, a.loop, a.first) < std::tie(b.x0, b.loop, b.first);
  });
  std::vector<Event> events;
  for (std::size_t i = 0; i < chains.size(); ++i)
    for (std::size_t j = i + 1; j < chains.size() && chains[j].x0 <= chains[i].x1; ++j)
      if (chains[j].run != chains[i].run && chains[j].y0 <= chains[i].y1 && chains[i].y0 <= chains[j].y1)
        chain_pair_crossings(loops, chains[i], chains[j], events);
  return events;
}

}  // namespace vepro::amobs::detail
