// The fast ΔY10 decoder on every axis of the benchmark data: the project's five cases and the synthetic
// trajectories, each decoded to its samples and compared with the reference decoder call by call.
#include "bench/dy10/project_cases.h"
#include "bench/dy10/trajectories.h"
#include "fast_vs_reference.h"

#include <gtest/gtest.h>

namespace vepro::dy10 {
namespace {

void check(const bench::Trajectory& t) {
  for (std::size_t axis = 0; axis < t.axes.size(); ++axis) {
    const std::vector<int64_t>& y = t.axes[axis];
    const std::vector<uint32_t> image = encode_auto(y);
    EXPECT_EQ(decode(image).samples, y) << t.name << " axis " << axis;
    // Whole, in the cursor's 4096-sample windows, and in odd calls that cut items and runs.
    for (uint32_t chunk : {std::numeric_limits<uint32_t>::max(), 4096u, 777u})
      EXPECT_EQ(testing::difference(image, chunk), "") << t.name << " axis " << axis << " chunk " << chunk;
  }
}

TEST(Dy10FastCases, TheProjectCasesDecodeAsTheReferenceDoes) {
  const auto cases = bench::project_cases(VEPRO_CASES_DRAWINGS);
  ASSERT_EQ(cases.size(), 5u);
  for (const auto& t : cases) check(t);
}

TEST(Dy10FastCases, TheSyntheticTrajectoriesDecodeAsTheReferenceDoes) {
  const auto trajectories = bench::all_trajectories(60);
  ASSERT_EQ(trajectories.size(), 8u);
  for (const auto& t : trajectories) check(t);
}

}  // namespace
}  // namespace vepro::dy10
