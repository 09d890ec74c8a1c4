// The sample-rate feed control and the setpoint CSV.
#include "net/stream.h"

#include "net/messages.h"

#include <gtest/gtest.h>

#include <sstream>

namespace vepro::net {
namespace {

std::shared_ptr<const SetpointTable> counting_table(size_t rows) {
  auto t = std::make_shared<SetpointTable>();
  t->axes = 1;
  for (size_t i = 0; i < rows; ++i) t->values.insert(t->values.end(), {int64_t(i), int64_t(10 * i), 7, 0});
  return t;
}

std::vector<int64_t> run_feed(FeedControl& feed, const std::vector<int32_t>& feeds_per_tick) {
  std::vector<int64_t> ts;
  std::vector<int64_t> row(4);
  for (int32_t f : feeds_per_tick) {
    if (!feed.next(f, row)) break;
    ts.push_back(row[0]);
  }
  return ts;
}

TEST(SampleRateFeed, FullFeedReproducesTheStream) {
  SampleRateFeed feed(counting_table(5));
  EXPECT_EQ(run_feed(feed, std::vector<int32_t>(10, kFeedMax)), (std::vector<int64_t>{0, 1, 2, 3, 4}));
}

TEST(SampleRateFeed, HalfFeedHoldsEachSetpointTwoTicks) {
  SampleRateFeed feed(counting_table(3));
  EXPECT_EQ(run_feed(feed, std::vector<int32_t>(10, 500)), (std::vector<int64_t>{0, 0, 1, 1, 2, 2}));
}

TEST(SampleRateFeed, ReversalWalksBackAndStopsAtTheStart) {
  SampleRateFeed feed(counting_table(4));
  EXPECT_EQ(run_feed(feed, {1000, 1000, 1000, -1000, -1000, -1000, -1000, 1000, 1000, 1000, 1000, 1000}),
            (std::vector<int64_t>{0, 1, 2, 3, 2, 1, 0, 0, 1, 2, 3}));
  EXPECT_EQ(feed.sample(), 3u);
}

TEST(SetpointTable, Check) {
  SetpointTable t;
  t.axes = 2;
  t.values = {1, 2, 3, 4, 5};
  EXPECT_EQ(t.check(), std::nullopt);
  t.values.push_back(6);
  EXPECT_NE(t.check(), std::nullopt);
  t.axes = 10;
  EXPECT_NE(t.check(), std::nullopt);
}

TEST(Csv, SameFormatAsVeproRun) {
  std::ostringstream out;
  write_csv_header(out, 4);
  write_csv_rows(out, std::vector<int64_t>{0, 1, -2, 3, 4, 385895968, 1, 1, 5, 6, 7, 8, 0, 0}, 7);
  EXPECT_EQ(out.str(), "t,x,y,z,a,plc,rapid\n0,1,-2,3,4,385895968,1\n1,5,6,7,8,0,0\n");
}

}  // namespace
}  // namespace vepro::net
