// The traced-bitmap cross-check against Clipper, shared by the fast test and the labelled-slow one.
#pragma once

#include "amobs/amobs.h"
#include "bitmap_outline.h"
#include "reference.h"

#include <gtest/gtest.h>

#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace vepro::amobs::test {

inline std::string describe(const std::vector<Polyline>& sets) {
  std::ostringstream s;
  for (const Polyline& c : sets) {
    s << "{";
    for (Point p : c.points) s << p.x << "," << p.y << " ";
    s << "} ";
  }
  return s.str();
}

// One bitmap: its outline traced with random options, offset at radii scaled to the pixel size (none a multiple
// of half a pixel, where offsets of parallel edges would touch exactly: one loop or two is then a matter of
// convention, see docs/design/amobs.md). Returns the number of failing radii and reports the first few.
inline int check_bitmap(std::mt19937& rng, int index, int size, int& reported) {
  const int kind = index % 5;
  const Bitmap bitmap = random_bitmap(rng, kind, size);
  TraceOptions options;
  options.pixel = index % 3 == 0 ? 10 : index % 3 == 1 ? 40 : 100;
  options.saddle = static_cast<Saddle>(rng() % 3);
  options.keep_collinear = rng() % 2;
  options.reverse_some = rng() % 2;
  options.split_column = rng() % 4 == 0 ? static_cast<int>(rng() % size) : -1;
  const std::vector<Polyline> sets = trace(bitmap, options, rng);
  if (sets.empty()) return 0;
  int failures = 0;
  for (double factor : {-2.3, -0.7, -0.3, 0.35, 1.3, 3.7}) {
    const double r = factor * options.pixel;
    const std::vector<Polyline> ours = offset(sets, r);
    const std::vector<Polyline> reference = clipper_offset(sets, r);
    bool closed = true;
    for (const Polyline& c : ours) closed &= c.closed;
    const double distance = hausdorff(ours, reference);
    const Accuracy e = accuracy(sets, ours, r);  // the fuzz target's band at ε = 1
    const bool in_band = e.points == 0 || (e.min >= -1.76 && e.max <= 0.76);
    if (ours.size() == reference.size() && closed && distance <= 10 && in_band) continue;
    ++failures;
    if (reported++ < 5)
      ADD_FAILURE() << "bitmap " << index << " (kind " << kind << ", saddle " << static_cast<int>(options.saddle)
                    << ", split " << options.split_column << "), r = " << r << ": " << ours.size() << " loops"
                    << (closed ? "" : " (some open)") << ", Clipper " << reference.size() << ", Hausdorff "
                    << distance << ", e(j) " << e.min << ".." << e.max << "\n  sets: " << describe(sets);
  }
  return failures;
}

inline int check_bitmaps(unsigned seed, int count, int min_size, int max_size) {
  std::mt19937 rng(seed);
  int failures = 0, reported = 0;
  for (int i = 0; i < count; ++i)
    failures += check_bitmap(rng, i, min_size + static_cast<int>(rng() % (max_size - min_size + 1)), reported);
  return failures;
}

}  // namespace vepro::amobs::test
