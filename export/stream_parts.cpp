// Move kinds (entries are a run's first descent), runs (retract-separated pieces of cutting), levels (their
// lowest Zs) and lengths of a stream.
#include "stream_parts.h"

#include <algorithm>
#include <cmath>

namespace vepro::output {

// An entry is a run of feed moves going down that begins after a rapid or after at least kSettled level moves
// (the floor of the level above, where the tool goes on down without a retract). Up to kStall level moves
// inside the run (a Z step that rounds to zero on a short segment of a ramp) belong to it when it goes on down.
std::vector<MoveKind> move_kinds(const std::vector<StreamPoint>& stream) {
  constexpr std::size_t kSettled = 3, kStall = 2;
  std::vector<MoveKind> kinds(stream.size(), MoveKind::kRapid);
  bool entering = false, may_enter = true;  // in an entry; a descent here would begin one
  std::size_t level = 0;                    // level moves since the last descent
  for (std::size_t i = 1; i < stream.size(); ++i) {
    if (stream[i].rapid) {
      entering = false, may_enter = true, level = 0;
      continue;
    }
    kinds[i] = MoveKind::kCut;
    if (stream[i].z < stream[i - 1].z) {
      if (entering && level > 0)
        for (std::size_t k = i - level; k < i; ++k) kinds[k] = MoveKind::kPlunge;  // the stall was part of it
      entering = entering || may_enter || level >= kSettled;
      if (entering) kinds[i] = MoveKind::kPlunge;
      may_enter = false, level = 0;
    } else if (stream[i].z == stream[i - 1].z) {
      ++level;
      if (level > kStall) entering = false;
    } else {
      entering = false, may_enter = false, level = 0;
    }
  }
  return kinds;
}

StreamParts split_parts(const std::vector<StreamPoint>& stream) {
  StreamParts parts;
  parts.run_of.assign(stream.size(), 0);
  for (std::size_t i = 1; i < stream.size(); ++i) {
    if (stream[i].rapid) continue;
    if (parts.run_of[i - 1] == 0)  // after a rapid, or the first move
      parts.runs.push_back({i, i, 0, stream[i - 1].z});
    StreamParts::Run& run = parts.runs.back();
    run.last = i;
    run.lowest_z = std::min({run.lowest_z, stream[i].z});
    parts.run_of[i] = static_cast<std::uint32_t>(parts.runs.size());
  }
  for (const StreamParts::Run& p : parts.runs) parts.level_z.push_back(p.lowest_z);
  std::sort(parts.level_z.begin(), parts.level_z.end(), std::greater<>());
  parts.level_z.erase(std::unique(parts.level_z.begin(), parts.level_z.end()), parts.level_z.end());
  for (StreamParts::Run& p : parts.runs)
    p.level = static_cast<std::uint32_t>(
        std::lower_bound(parts.level_z.begin(), parts.level_z.end(), p.lowest_z, std::greater<>()) - parts.level_z.begin() + 1);
  return parts;
}

StreamFigures measure(const std::vector<StreamPoint>& stream, double counts_per_mm, const std::vector<bool>& keep) {
  StreamFigures f;
  for (std::size_t i = 0; i < stream.size(); ++i) {
    if (!keep.empty() && !keep[i]) continue;
    ++f.setpoints;
    if (i == 0) continue;
    const double d = std::sqrt(std::pow(double(stream[i].x) - stream[i - 1].x, 2) + std::pow(double(stream[i].y) - stream[i - 1].y, 2) +
                               std::pow(double(stream[i].z) - stream[i - 1].z, 2)) / counts_per_mm;
    (stream[i].rapid ? f.rapid_mm : f.cutting_mm) += d;
  }
  return f;
}

}  // namespace vepro::output
