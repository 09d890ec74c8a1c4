// The feed interpolator (against `vepro run --feed`'s resampling, reversal, hold) and the setpoint CSV.
#include "net/stream.h"

#include "net/messages.h"
#include "peripherals/feed.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

namespace vepro::net {
namespace {

// Two axes, a rapid approach, PLC words that change along the path and events on some setpoints.
std::shared_ptr<const SetpointTable> path_table(size_t rows) {
  auto t = std::make_shared<SetpointTable>();
  t->axes = 2;
  for (size_t i = 0; i < rows; ++i) {
    const auto n = static_cast<int64_t>(i);
    const bool event = n % 7 == 3;
    t->values.insert(t->values.end(), {n, 37 * n - 100, -n * n, 1000 + n / 4, (n < 3 ? kRapidFlag : 0) | (event ? kEventFlag : 0),
                                       event ? -5 * n : 0});
  }
  return t;
}

// The table as the DCU's setpoint block, for periph::resample.
periph::SetpointBlock as_block(const SetpointTable& t, size_t rows) {
  periph::SetpointBlock b;
  b.dim = t.axes;
  for (size_t i = 0; i < rows; ++i) {
    const auto r = t.row(i);
    for (int a = 1; a <= t.axes; ++a) b.axes.push_back(static_cast<int32_t>(r[a]));
    b.plc.push_back(static_cast<uint32_t>(r[t.axes + 1]));
    b.flags.push_back(static_cast<uint8_t>(r[t.axes + 2]));
    b.event.push_back(static_cast<int32_t>(r[t.axes + 3]));
  }
  return b;
}

// Interpolated rows without the t column, in the block's layout.
periph::SetpointBlock as_block(const std::vector<std::vector<int64_t>>& rows, int axes) {
  SetpointTable t;
  t.axes = axes;
  for (const auto& r : rows) t.values.insert(t.values.end(), r.begin(), r.end());
  return as_block(t, rows.size());
}

// Ticks at feeds[k] for row k (row 0's feed is not used) until the path ends or the feeds run out.
std::vector<std::vector<int64_t>> ticks(FeedInterpolator& f, int axes, const std::vector<int32_t>& feeds) {
  std::vector<std::vector<int64_t>> rows;
  std::vector<int64_t> row(static_cast<size_t>(axes) + 4);
  for (int32_t feed : feeds) {
    if (!f.next(feed, row)) break;
    rows.push_back(row);
  }
  return rows;
}

TEST(FeedInterpolator, ConstantFeedIsExactlyVeproRunFeed) {
  const auto table = path_table(60);
  for (int32_t feed : {1000, 999, 700, 500, 370, 250, 7, 1}) {
    FeedInterpolator f(table);
    const auto rows = ticks(f, 2, std::vector<int32_t>(200'000, feed));
    EXPECT_EQ(as_block(rows, 2), periph::resample(as_block(*table, table->rows()), feed)) << "feed " << feed;
    EXPECT_EQ(f.sample(), 59u);
  }
}

TEST(FeedInterpolator, FullFeedReproducesTheStream) {
  const auto table = path_table(40);
  FeedInterpolator f(table);
  const auto rows = ticks(f, 2, std::vector<int32_t>(100, kFeedMax));
  ASSERT_EQ(rows.size(), 40u);
  for (size_t i = 0; i < rows.size(); ++i) EXPECT_TRUE(std::ranges::equal(rows[i], table->row(i))) << "row " << i;
}

TEST(FeedInterpolator, ReversalRetracesThePathAndStopsCleanlyAtTheStart) {
  const auto table = path_table(50);
  for (int32_t back : {-1000, -640, -3}) {
    FeedInterpolator f(table);
    // 20 ticks forward to setpoint 20, then back until well past the time to reach the start.
    std::vector<int32_t> feeds(21, kFeedMax);
    feeds.resize(21 + 20 * 1000 / -back + 30, back);
    const auto rows = ticks(f, 2, feeds);
    ASSERT_EQ(rows.size(), feeds.size()) << "the path does not end at its start";
    // From setpoint 20 back it is `vepro run --feed` backwards over the first 21 setpoints...
    const auto backwards = periph::resample(as_block(*table, 21), back);
    const std::vector<std::vector<int64_t>> retraced(rows.begin() + 20, rows.begin() + 20 + static_cast<std::ptrdiff_t>(backwards.size()));
    EXPECT_EQ(as_block(retraced, 2), backwards) << "feed " << back;
    // ...and then the axes hold at the first setpoint, without events.
    const auto first = table->row(0);
    for (size_t i = 20 + backwards.size(); i < rows.size(); ++i) {
      EXPECT_EQ(rows[i][1], first[1]);
      EXPECT_EQ(rows[i][2], first[2]);
      EXPECT_EQ(rows[i][4] & kEventFlag, 0);
    }
    EXPECT_TRUE(f.holds(back));
    EXPECT_FALSE(f.holds(1));
    EXPECT_EQ(f.sample(), 0u);
  }
}

TEST(FeedInterpolator, IntermediatePositionsAndDirectionChangesMidSegment) {
  auto table = std::make_shared<SetpointTable>();
  table->axes = 1;
  for (int64_t i = 0; i < 4; ++i) table->values.insert(table->values.end(), {i, 100 * i, 10 + i, 0, 0});
  // Setpoint 1 has event 42.
  table->values[5 + 3] = kEventFlag, table->values[5 + 4] = 42;
  FeedInterpolator f(table);
  const auto rows = ticks(f, 1, {0, 300, 300, 300, 300, -500, -500, 0, 1000, 1000, 1000, 1000, -1000});
  std::vector<int64_t> x, events, plc;
  for (const auto& r : rows) x.push_back(r[1]), events.push_back(r[4]), plc.push_back(r[2]);
  EXPECT_EQ(x, (std::vector<int64_t>{0, 30, 60, 90, 120, 70, 20, 20, 120, 220, 300}));
  // Setpoint 1 is passed going forwards, again going back, and a third time going forwards.
  EXPECT_EQ(events, (std::vector<int64_t>{0, 0, 0, 0, 42, 42, 0, 0, 42, 0, 0}));
  // The move a row lies on gives its PLC word: the move arriving at the setpoint ahead, or going back the move
  // being retraced (0 to 1 here), and held rows keep theirs.
  EXPECT_EQ(plc, (std::vector<int64_t>{10, 11, 11, 11, 12, 11, 11, 11, 12, 13, 13}));
  EXPECT_EQ(f.sample(), 3u);
  EXPECT_EQ(rows.back()[0], 3);
}

TEST(FeedInterpolator, FeedZeroHoldsPosition) {
  const auto table = path_table(10);
  FeedInterpolator f(table);
  const auto rows = ticks(f, 2, {0, 1000, 1000, 1000, 450, 0, 0, 0, 0});
  ASSERT_EQ(rows.size(), 9u);
  for (size_t i = 5; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i][1], rows[4][1]);
    EXPECT_EQ(rows[i][2], rows[4][2]);
  }
  EXPECT_NE(rows[4][1], rows[3][1]);
  EXPECT_TRUE(f.holds(0));
}

TEST(FeedInterpolator, EndsAtTheLastSetpointWhateverTheFeed) {
  const auto table = path_table(3);
  FeedInterpolator f(table);
  std::vector<int64_t> row(6);
  EXPECT_EQ(ticks(f, 2, {1000, 1000, 1000}).size(), 3u);
  EXPECT_FALSE(f.next(-1000, row));
  FeedInterpolator one(path_table(1));
  EXPECT_TRUE(one.next(1000, row));
  EXPECT_FALSE(one.next(1000, row));
  FeedInterpolator empty(std::make_shared<SetpointTable>());
  EXPECT_FALSE(empty.next(1000, row));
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
