// The memory budget of a job: the estimates before any work and the guard on the stream as it runs.
#include "jobs/job_budget.h"
#include "peripherals/fault.h"

#include <gtest/gtest.h>

namespace {

using namespace vepro;

periph::SetpointBlock rows(int n) {
  periph::SetpointBlock b;
  b.dim = 3;
  for (int i = 0; i < n; ++i) {
    b.axes.insert(b.axes.end(), {i, 2 * i, -i});
    b.plc.push_back(0), b.event.push_back(0), b.flags.push_back(0);
  }
  return b;
}

TEST(Budget, TheGuardKeepsTheStreamUpToItsLimitThenFaultsOnce) {
  jobs::BudgetSink sink(3, 10);
  sink.write(rows(8));
  EXPECT_FALSE(sink.over());
  EXPECT_THROW(sink.write(rows(8)), periph::FaultError);
  EXPECT_TRUE(sink.over());
  EXPECT_NO_THROW(sink.write(rows(8)));  // the machine's last block after the fault
  EXPECT_EQ(sink.memory.stream.size(), 8u);
  jobs::BudgetSink unlimited(3, 0);
  for (int i = 0; i < 4; ++i) unlimited.write(rows(1000));
  EXPECT_EQ(unlimited.memory.stream.size(), 4000u);
}

TEST(Budget, EstimatesGrowWithTheSweepAndAreRefusedWithTheFigure) {
  jobs::BaseSet square;  // 16 mm, counts
  square.points = {{0, 0}, {16000, 0}, {16000, 16000}, {0, 16000}};
  square.closed = true;
  jobs::PocketOptions o;
  o.depth = 2, o.step_down = 1, o.stepover = 1;
  const double coarse = jobs::pocket_setpoints({square}, o);
  o.stepover = 0.1;
  const double fine = jobs::pocket_setpoints({square}, o);
  // 256 mm² at 0.1 mm is 2,560 mm of passes a level: 51,200 setpoints of 50 µm, two levels.
  EXPECT_NEAR(fine, 2 * (256e6 / 100 / 50 + 1280), 1);
  EXPECT_NEAR(coarse, 2 * (256e6 / 1000 / 50 + 1280), 1);  // the walls stay, the sweep shrinks ten times
  EXPECT_NO_THROW(jobs::check_budget(fine, 0, "no budget"));
  EXPECT_NO_THROW(jobs::check_budget(fine, std::uint64_t(fine * jobs::kJobBytesPerSetpoint) + 1, "fits"));
  try {
    jobs::check_budget(fine, 1000000, "--stepover 0.1");
    FAIL() << "not refused";
  } catch (const jobs::JobOptionError& e) {
    EXPECT_NE(std::string(e.what()).find("--stepover 0.1: about 1.05e+05 setpoints, about 16.0 MiB, more than --max-memory 1000000"),
              std::string::npos) << e.what();
  }
  // A finish: every pass follows the tip curve at one setpoint per 50 µm, plus the step to the next pass.
  const std::vector<jobs::CountPoint> tip{{0, 0}, {40000, 0}};
  EXPECT_NEAR(jobs::finish_setpoints(tip, 41, 1000), 41 * (800 + 20 + 1), 1e-6);
}

}  // namespace
