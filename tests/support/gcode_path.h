// The path of G-code moves as LinuxCNC interprets them (lines; arcs with a spiral radius and helical Z), and how
// far a run of setpoints lies from it: shared by the fitter's unit tests and the tests that read rs274's output.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace vepro::test {

struct PathMove {
  std::array<double, 3> start{}, end{};
  bool arc = false;
  std::array<double, 2> center{};  // arcs: XY
  int rotation = 0;                // arcs: +1 counter-clockwise (G3), -1 clockwise (G2), as rs274's ARC_FEED
};

inline double distance_to_line(const std::array<double, 3>& q, const PathMove& m) {
  double d[3], v[3], dd = 0, vd = 0;
  for (int k = 0; k < 3; ++k) d[k] = m.end[k] - m.start[k], v[k] = q[k] - m.start[k], dd += d[k] * d[k], vd += v[k] * d[k];
  const double t = dd > 0 ? std::clamp(vd / dd, 0.0, 1.0) : 0.0;
  double e = 0;
  for (int k = 0; k < 3; ++k) e += (v[k] - t * d[k]) * (v[k] - t * d[k]);
  return std::sqrt(e);
}

// The arc's sweep from the start's angle to the end's the way it turns, a full turn when the end is the start;
// the radius runs linearly from start to end (LinuxCNC's spiral for a mismatched end), Z linearly in the angle.
// The distance is to the path's point at the query's own angle (clamped to the sweep), an upper bound of the
// distance to the path.
inline double distance_to_arc(const std::array<double, 3>& q, const PathMove& m) {
  constexpr double kTurn = 6.283185307179586;
  const auto angle = [&](double x, double y) { return std::atan2(y - m.center[1], x - m.center[0]); };
  const double a0 = angle(m.start[0], m.start[1]);
  const auto turned = [&](double a) {  // from a0 the way the arc turns, in [0, 2 pi)
    double t = m.rotation * (a - a0);
    while (t < 0) t += kTurn;
    while (t >= kTurn) t -= kTurn;
    return t;
  };
  const bool closed = m.start[0] == m.end[0] && m.start[1] == m.end[1];
  const double sweep = closed ? kTurn : turned(angle(m.end[0], m.end[1]));
  const double r0 = std::hypot(m.start[0] - m.center[0], m.start[1] - m.center[1]);
  const double r1 = std::hypot(m.end[0] - m.center[0], m.end[1] - m.center[1]);
  double best = INFINITY;
  // The query's angle, and one turn on for a closed arc whose query sits at the start's angle.
  for (double t : {turned(angle(q[0], q[1])), turned(angle(q[0], q[1])) + kTurn, 0.0, sweep}) {
    if (t > sweep) continue;
    const double f = t / sweep, r = r0 + (r1 - r0) * f, a = a0 + m.rotation * t;
    const double px = m.center[0] + r * std::cos(a), py = m.center[1] + r * std::sin(a), pz = m.start[2] + (m.end[2] - m.start[2]) * f;
    best = std::min(best, std::hypot(q[0] - px, q[1] - py, q[2] - pz));
  }
  return best;
}

inline double distance_to_move(const std::array<double, 3>& q, const PathMove& m) {
  return m.arc ? distance_to_arc(q, m) : distance_to_line(q, m);
}

// The largest distance of a setpoint to the moves, walking both in order: a setpoint belongs to the current move
// until one lies on its end (every move ends on a setpoint), after which the next move is current; a setpoint on
// the current move's start (a repeated one) stays on it. Infinity when the setpoints do not take the moves to
// their end, so a path that leaves the stream's order cannot pass.
inline double largest_deviation(const std::vector<std::array<double, 3>>& points, const std::vector<PathMove>& moves) {
  const auto same = [](const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return std::fabs(a[0] - b[0]) < 0.05 && std::fabs(a[1] - b[1]) < 0.05 && std::fabs(a[2] - b[2]) < 0.05;
  };
  std::size_t at = 0;
  bool inside = false;  // a setpoint off the current move's start has been on it (a full circle ends on its start)
  double worst = 0;
  for (const auto& q : points) {
    if (at == moves.size()) return INFINITY;
    const PathMove& m = moves[at];
    worst = std::max(worst, distance_to_move(q, m));
    const bool on_start = same(q, m.start);
    if (same(q, m.end) && (inside || !on_start)) {
      ++at;
      inside = false;
    } else if (!on_start) {
      inside = true;
    }
  }
  return at == moves.size() ? worst : INFINITY;
}

// The motion of `rs274 -g` output (canonical calls in mm, four decimals), in counts: STRAIGHT_TRAVERSE and
// STRAIGHT_FEED as lines, ARC_FEED(x, y, cx, cy, rotation, z, ...) in the XY plane as arcs, each from where the one
// before ends (rs274 starts at its origin). `traverses` counts the STRAIGHT_TRAVERSE calls.
inline std::vector<PathMove> read_canon(const std::string& file, double counts_per_mm, std::size_t* traverses = nullptr) {
  std::ifstream in(file);
  std::vector<PathMove> moves;
  std::array<double, 3> at{0, 0, 0};
  for (std::string line; std::getline(in, line);) {
    const bool traverse = line.find("STRAIGHT_TRAVERSE(") != std::string::npos;
    const bool arc = line.find("ARC_FEED(") != std::string::npos;
    if (!traverse && !arc && line.find("STRAIGHT_FEED(") == std::string::npos) continue;
    PathMove m;
    m.start = at;
    const char* args = line.c_str() + line.find('(') + 1;
    if (arc) {
      double x = 0, y = 0, cx = 0, cy = 0, z = 0;
      int rotation = 0;
      if (std::sscanf(args, "%lf, %lf, %lf, %lf, %d, %lf", &x, &y, &cx, &cy, &rotation, &z) != 6) continue;
      m.arc = true;
      m.end = {x * counts_per_mm, y * counts_per_mm, z * counts_per_mm};
      m.center = {cx * counts_per_mm, cy * counts_per_mm};
      m.rotation = rotation > 0 ? 1 : -1;
    } else {
      double x = 0, y = 0, z = 0;
      if (std::sscanf(args, "%lf, %lf, %lf", &x, &y, &z) != 3) continue;
      m.end = {x * counts_per_mm, y * counts_per_mm, z * counts_per_mm};
      if (traverse && traverses) ++*traverses;
    }
    moves.push_back(m);
    at = m.end;
  }
  return moves;
}

}  // namespace vepro::test
