// The TMU across threads: auxiliary kernels sleep until STA, the master sleeps until every TIC.
#include "peripherals/tmu.h"

#include <gtest/gtest.h>

#include <thread>
#include <vector>

using namespace vepro::periph;

TEST(TmuThreads, RoundsHandOverSnapshotsAndResults) {
  constexpr int kAux = 4, kRounds = 200;
  Tmu tmu(kAux + 1);
  std::vector<std::thread> threads;
  for (int k = 1; k <= kAux; ++k)
    threads.emplace_back([&tmu, k] {
      for (;;) {
        tmu.wait_for_round(k);
        if (tmu.is_shut_down()) return;
        auto round = tmu.take_round(k);
        ASSERT_TRUE(round) << "kernel " << k << " woke without a round";
        RegisterFile mine = std::move(*round);
        mine.set_r(5, mine.r(4) * 10 + k);
        tmu.tic(k, mine.share());
        tmu.end_round(k);
      }
    });
  for (int round = 0; round < kRounds; ++round) {
    for (int k = 1; k <= kAux; ++k) {
      while (tmu.busy(k)) {
        uint64_t seen = tmu.generation();
        if (tmu.busy(k)) tmu.wait_change(seen);
      }
      RegisterFile f(2);
      f.set_r(4, round);
      tmu.start(k, std::move(f));
    }
    for (;;) {
      uint64_t seen = tmu.generation();
      if (tmu.check_wait(0b1111) == Tmu::WaitState::kReady) break;
      tmu.wait_change(seen);
    }
    tmu.mark_waited(0b1111);
    for (int k = 1; k <= kAux; ++k) ASSERT_EQ(tmu.published(k).r(5), round * 10 + k);
  }
  tmu.shutdown();
  for (auto& t : threads) t.join();
}
