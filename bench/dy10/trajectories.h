// Synthetic CNC trajectories in encoder counts for the ΔY10 benchmarks: constant feed, ramps and contours.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace vepro::dy10::bench {

struct Trajectory {
  std::string name;
  std::vector<std::vector<int64_t>> axes;
};

// Resolution 1000 counts/mm (1 µm) unless a case says otherwise; every case lasts `seconds`.
inline int64_t counts(double mm, double per_mm) { return std::llround(mm * per_mm); }

// One axis at 3000 mm/min.
inline Trajectory constant_feed(double rate_hz, double seconds) {
  Trajectory t{"constant feed", {{}}};
  const double v = 50.0;  // mm/s
  for (int64_t k = 0; k < std::llround(rate_hz * seconds); ++k) t.axes[0].push_back(counts(v * k / rate_hz, 1000));
  return t;
}

// Point-to-point moves of random length, each a trapezoid: 2000 mm/s^2 up to 50 mm/s, cruise, brake, dwell.
inline Trajectory ramps(double rate_hz, double seconds) {
  Trajectory t{"accel/decel ramps", {{}}};
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> length(5, 120), dwell(0.05, 0.3);
  const double a = 2000, v_max = 50, dt = 1 / rate_hz;
  const int64_t total = std::llround(rate_hz * seconds);
  double x = 0, direction = 1;
  auto& out = t.axes[0];
  while (static_cast<int64_t>(out.size()) < total) {
    const double distance = length(rng);
    const double v_peak = std::min(v_max, std::sqrt(a * distance));
    const double t_ramp = v_peak / a, t_cruise = (distance - v_peak * t_ramp) / v_peak;
    const double duration = 2 * t_ramp + t_cruise;
    for (double s = dt; s <= duration && static_cast<int64_t>(out.size()) < total; s += dt) {
      double travelled;
      if (s < t_ramp) travelled = a * s * s / 2;
      else if (s < t_ramp + t_cruise) travelled = v_peak * t_ramp / 2 + v_peak * (s - t_ramp);
      else travelled = distance - a * (duration - s) * (duration - s) / 2;
      out.push_back(counts(x + direction * travelled, 1000));
    }
    x += direction * distance;
    for (double s = 0; s < dwell(rng) && static_cast<int64_t>(out.size()) < total; s += dt)
      out.push_back(counts(x, 1000));
    direction = -direction;
  }
  return t;
}

// X and Y of a 50 mm circle at 2000 mm/min, 10000 counts/mm (the Bottle's resolution).
inline Trajectory circle(double rate_hz, double seconds) {
  Trajectory t{"circle R50", {{}, {}}};
  const double r = 50, omega = (2000.0 / 60) / r;
  for (int64_t k = 0; k < std::llround(rate_hz * seconds); ++k) {
    const double angle = omega * k / rate_hz;
    t.axes[0].push_back(counts(r * std::cos(angle), 10000));
    t.axes[1].push_back(counts(r * std::sin(angle), 10000));
  }
  return t;
}

// X and Y of a closed Catmull-Rom spline through 24 random points in a 200 mm square, one segment per second.
inline Trajectory spline(double rate_hz, double seconds) {
  Trajectory t{"spline", {{}, {}}};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coordinate(0, 200);
  std::vector<double> px(24), py(24);
  for (std::size_t i = 0; i < px.size(); ++i) px[i] = coordinate(rng), py[i] = coordinate(rng);
  auto at = [](const std::vector<double>& p, int64_t i) { return p[static_cast<std::size_t>(i % 24)]; };
  for (int64_t k = 0; k < std::llround(rate_hz * seconds); ++k) {
    const double s = k / rate_hz;
    const int64_t i = static_cast<int64_t>(s);
    const double u = s - static_cast<double>(i);
    for (int axis = 0; axis < 2; ++axis) {
      const auto& p = axis == 0 ? px : py;
      const double p0 = at(p, i), p1 = at(p, i + 1), p2 = at(p, i + 2), p3 = at(p, i + 3);
      const double v = 0.5 * (2 * p1 + (-p0 + p2) * u + (2 * p0 - 5 * p1 + 4 * p2 - p3) * u * u +
                              (-p0 + 3 * p1 - 3 * p2 + p3) * u * u * u);
      t.axes[axis].push_back(counts(v, 1000));
    }
  }
  return t;
}

// Every case at 1 kHz and 16 kHz.
inline std::vector<Trajectory> all_trajectories(double seconds) {
  std::vector<Trajectory> all;
  for (double rate : {1000.0, 16000.0})
    for (auto make : {constant_feed, ramps, circle, spline}) {
      Trajectory t = make(rate, seconds);
      t.name += rate == 1000 ? " 1kHz" : " 16kHz";
      all.push_back(std::move(t));
    }
  return all;
}

}  // namespace vepro::dy10::bench
