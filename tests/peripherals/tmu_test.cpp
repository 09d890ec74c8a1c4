// The TMU's round state machine driven from one thread: starts, TIC, WAI, END k, TER and every deadlock.
#include "peripherals/tmu.h"

#include <gtest/gtest.h>

using namespace vepro::periph;

namespace {
std::string fault_text(auto&& f, FaultKind expected) {
  try {
    f();
  } catch (const FaultError& e) {
    EXPECT_EQ(e.kind(), expected) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no fault";
  return {};
}
RegisterFile file_with_r4(int32_t v) {
  RegisterFile f(3);
  f.set_r(4, v);
  return f;
}
}  // namespace

TEST(Tmu, RoundTicWaitAndPublishedRegisters) {
  Tmu tmu(5);
  EXPECT_FALSE(tmu.busy(1));
  tmu.start(1, file_with_r4(7));
  EXPECT_TRUE(tmu.busy(1));
  EXPECT_EQ(tmu.unwaited_mask(), 1u);
  EXPECT_EQ(tmu.check_wait(1), Tmu::WaitState::kPending);
  auto snapshot = tmu.take_round(1);
  ASSERT_TRUE(snapshot);
  EXPECT_EQ(snapshot->r(4), 7);
  EXPECT_FALSE(tmu.take_round(1));
  EXPECT_EQ(tmu.check_wait(1), Tmu::WaitState::kPending);
  fault_text([&] { tmu.published(1); }, FaultKind::kKernel);
  tmu.tic(1, file_with_r4(8));
  EXPECT_EQ(tmu.check_wait(1), Tmu::WaitState::kReady);
  tmu.mark_waited(1);
  EXPECT_EQ(tmu.unwaited_mask(), 0u);
  EXPECT_EQ(tmu.published(1).r(4), 8);
  tmu.end_round(1);
  EXPECT_FALSE(tmu.busy(1));
  EXPECT_EQ(tmu.check_wait(1), Tmu::WaitState::kReady);  // the round's TIC still counts until the next STA
  EXPECT_EQ(tmu.published(1).r(4), 8);
  tmu.start(1, file_with_r4(9));
  fault_text([&] { tmu.published(1); }, FaultKind::kKernel);  // a new round: wait again first
}

TEST(Tmu, DeadlocksAreNamed) {
  Tmu tmu(5);
  EXPECT_NE(fault_text([&] { tmu.check_wait(0b10); }, FaultKind::kDeadlock).find("kernel 2, which no STA started"),
            std::string::npos);
  tmu.start(2, file_with_r4(0));
  tmu.take_round(2);
  tmu.end_round(2);
  EXPECT_NE(fault_text([&] { tmu.check_wait(0b10); }, FaultKind::kDeadlock).find("ended its round (END 2) without TIC"),
            std::string::npos);
  tmu.start(3, file_with_r4(0));
  tmu.terminate(0b100);
  EXPECT_NE(fault_text([&] { tmu.check_wait(0b100); }, FaultKind::kDeadlock).find("TER"), std::string::npos);
  EXPECT_FALSE(tmu.busy(3));  // never taken: the start is withdrawn
}

TEST(Tmu, TerminateStopsARunningRound) {
  Tmu tmu(3);
  tmu.start(1, file_with_r4(0));
  tmu.take_round(1);
  EXPECT_FALSE(tmu.stop_requested(1));
  tmu.terminate(1);
  EXPECT_TRUE(tmu.stop_requested(1));
  EXPECT_TRUE(tmu.busy(1));  // until the kernel notices and ends the round
  tmu.tic(1, file_with_r4(1));  // ignored: nobody listens to a terminated round
  tmu.end_round(1);
  EXPECT_FALSE(tmu.busy(1));
  tmu.start(1, file_with_r4(0));
  EXPECT_FALSE(tmu.stop_requested(1));
}

TEST(Tmu, MasksAreChecked) {
  Tmu tmu(5);
  tmu.check_mask(0b1111, "STA");
  EXPECT_NE(fault_text([&] { tmu.check_mask(0b10000, "STA"); }, FaultKind::kKernel).find("beyond 4"), std::string::npos);
  fault_text([&] { tmu.check_mask(0, "WAI"); }, FaultKind::kKernel);
  EXPECT_THROW(Tmu(0), std::invalid_argument);
}

TEST(Tmu, TicTwiceAndKernelFaults) {
  Tmu tmu(3);
  tmu.start(1, file_with_r4(0));
  tmu.take_round(1);
  tmu.tic(1, file_with_r4(0));
  fault_text([&] { tmu.tic(1, file_with_r4(0)); }, FaultKind::kKernel);
  tmu.start(2, file_with_r4(0));
  tmu.take_round(2);
  tmu.fail_round(2, {2, FaultKind::kCurve, "kernel 2 at 0x10: bad"});
  EXPECT_EQ(tmu.pending_fault()->message, "kernel 2 at 0x10: bad");
  EXPECT_EQ(fault_text([&] { tmu.check_wait(0b10); }, FaultKind::kCurve), "kernel 2 at 0x10: bad");
  EXPECT_EQ(fault_text([&] { tmu.start(2, file_with_r4(0)); }, FaultKind::kCurve), "kernel 2 at 0x10: bad");
  EXPECT_FALSE(tmu.pending_fault());  // reported once
}
