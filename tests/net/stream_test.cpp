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
  for (size_t i = 0; i < rows; ++i) t->values.insert(t->values.end(), {int64_t(i), int64_t(10 * i), 7, 0, 0});
  return t;
}

std::vector<int64_t> run_feed(FeedControl& feed, const std::vector<int32_t>& feeds_per_tick) {
  std::vector<int64_t> ts;
  std::vector<int64_t> row(5);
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
  t.values = {1, 2, 3, 4, 5, 6};
  EXPECT_EQ(t.check(), std::nullopt);
  t.values.push_back(7);
  EXPECT_NE(t.check(), std::nullopt);
  t.axes = 16;
  EXPECT_NE(t.check(), std::nullopt);
}

TEST(Csv, SameFormatAsVeproRun) {
  std::ostringstream out;
  write_csv_header(out, 4);
  // t is the sequence number; rapid and event come from the flags column.
  write_csv_rows(out, 41, std::vector<int64_t>{0, 1, -2, 3, 4, 385895968, kRapidFlag, 0, 1, 5, 6, 7, 8, 0, kEventFlag, -9}, 8);
  EXPECT_EQ(out.str(), "t,x,y,z,a,plc,rapid,event\n41,1,-2,3,4,385895968,1,\n42,5,6,7,8,0,0,-9\n");
  std::ostringstream wide;
  write_csv_header(wide, 11);
  EXPECT_EQ(wide.str(), "t,x,y,z,a,b,c,u,v,w,axis10,axis11,plc,rapid,event\n");
}

}  // namespace
}  // namespace vepro::net
