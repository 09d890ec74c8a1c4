// The last check of every output point against the base, and the base segments it and the queries use.
#include "stages.h"

#include <algorithm>

namespace vepro::amobs::detail {

// Every base segment.
std::vector<Segment> segments_of(const std::vector<BaseSet>& sets) {
  std::vector<Segment> segments;
  for (std::int32_t id = 0; id < static_cast<std::int32_t>(sets.size()); ++id) {
    const BaseSet& s = sets[id];
    const std::size_t n = s.points.size();
    if (n == 1) segments.push_back({s.points[0], s.points[0], id, false});
    const std::size_t count = s.closed && n > 2 ? n : n - 1;
    for (std::size_t i = 0; i < count; ++i) segments.push_back({s.points[i], s.points[(i + 1) % n], id, s.closed});
    if (s.closed && n == 2) segments.push_back({s.points[1], s.points[0], id, true});
  }
  return segments;
}

// The last check of every output point against the base sets, by the rule the pieces were judged by: a point
// closer than `reach` splits its curve there, and the runs of valid points stay as open curves. The pieces are
// judged by three probes each, which some inputs defeat: a set that runs back over itself along a line gives
// a raw loop lying on itself, judged as one piece, and a sliver's nearly parallel raw offsets can leave a
// piece whose probes are valid and whose other points are not (docs/design/amobs.md, "Open limits"). With this no
// output point lies closer than `reach` to a base set, whatever the votes said: a tool path never cuts into
// the base. It queries the segment tree, whose cost does not grow with the reach.
std::vector<Polyline> without_interference(std::vector<Polyline> curves, const SegmentTree& tree, double reach) {
  std::vector<Polyline> out;
  out.reserve(curves.size());
  for (Polyline& curve : curves) {
    const std::size_t n = curve.points.size();
    std::vector<bool> too_close(n);
    std::size_t first = n;
    for (std::size_t i = 0; i < n; ++i)
      if ((too_close[i] = tree.any_within(curve.points[i], reach)) && first == n) first = i;
    if (first == n) {
      out.push_back(std::move(curve));
      continue;
    }
    // A closed curve's run of valid points may go on across its start, so its walk begins after a bad point.
    const std::size_t start = curve.closed ? first + 1 : 0;
    Polyline run{{}, false};
    auto keep_run = [&] {
      if (run.points.size() >= 2) out.push_back(std::move(run));
      run = Polyline{{}, false};
    };
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t i = (start + k) % n;
      if (too_close[i]) {
        keep_run();
      } else {
        run.points.push_back(curve.points[i]);
      }
    }
    keep_run();
  }
  return out;
}

// Where closed sets touch, the offsets are built from the regularized chords and measured from the regularized
// samples, and the two regions can differ (an edge that cancels in one survives in the other): a thin ring of
// the chords then gave a loop 25 counts beyond r from the samples' region (fuzz input in docs/design/amobs.md, "Open
// limits"). A curve with a point farther than `beyond` from every base segment offsets no part of that region
// and is dropped (an offset's points lie within 3ε/4 of r, Output).
std::vector<Polyline> without_strays(std::vector<Polyline> curves, const SegmentTree& tree, double beyond) {
  std::uint32_t witness = SegmentTree::kNoWitness;  // a curve's points in order are near the same base
  std::erase_if(curves, [&](const Polyline& curve) {
    return std::any_of(curve.points.begin(), curve.points.end(),
                       [&](Point p) { return !tree.any_within(p, beyond, witness); });
  });
  return curves;
}

}  // namespace vepro::amobs::detail
