// Determinism under thread timing: Table 5-5 (four auxiliary threads) and its two-kernel cut, with random yields
// injected before instructions, give a bit-identical stream in every run, equal to Table 5-3's.
#include <gtest/gtest.h>

#include <random>
#include <thread>

#include "thesis_data.h"
#include "vm_test_util.h"

using namespace vepro;
using namespace vepro::vm::testing;

namespace {
#if defined(__SANITIZE_THREAD__) || defined(__SANITIZE_ADDRESS__)
constexpr int kRuns = 40;  // sanitized runs are ten times slower; the release suite runs the full count
#else
constexpr int kRuns = 200;
#endif

object::Program thesis(const std::string& name) {
  auto r = assembler::assemble_file(std::string(VEPRO_EXAMPLES) + "/thesis/" + name);
  EXPECT_TRUE(r.ok()) << name << " does not assemble";
  object::Program p = with_thesis_memory(*r.program, 0);  // zero offsets: cheap GCOs, many runs
  p.config.sil = 4000;  // few setpoints per pass: the runs exercise the kernels, not the DCU
  return p;
}
}  // namespace

class Determinism : public ::testing::TestWithParam<const char*> {};

TEST_P(Determinism, BitIdenticalToTable53UnderRandomYields) {
  object::Program sequential = thesis("table5-3.vasm"), parallel = thesis(GetParam());
  vm::MachineOptions options;
  options.safe_z_register = 6;
  options.threaded = false;
  VmRun reference = run_program(sequential, options);
  ASSERT_FALSE(reference.result.fault) << reference.fault_text();
  ASSERT_GT(reference.stream().size(), 1000u);

  options.threaded = true;
  for (int round = 0; round < kRuns; ++round) {
    std::atomic<uint64_t> seed{static_cast<uint64_t>(round) * 7919u + 1};
    options.before_instruction = [&seed](int kernel, size_t pc) {
      thread_local std::minstd_rand rng;
      thread_local uint64_t seeded = 0;
      if (seeded != seed.load(std::memory_order_relaxed) + static_cast<uint64_t>(kernel)) {
        seeded = seed.load(std::memory_order_relaxed) + static_cast<uint64_t>(kernel);
        rng.seed(static_cast<unsigned>(seeded));
      }
      if ((rng() + pc) % 3 == 0) std::this_thread::yield();
    };
    VmRun run = run_program(parallel, options);
    ASSERT_FALSE(run.result.fault) << "run " << round << ": " << run.fault_text();
    ASSERT_EQ(run.stream(), reference.stream()) << "run " << round << " differs";
  }
}

INSTANTIATE_TEST_SUITE_P(ParallelRewrites, Determinism, ::testing::Values("table5-5.vasm", "table5-5-two-kernels.vasm"),
                         [](const auto& info) { return std::string(info.param[8] == '-' ? "TwoKernels" : "Table55"); });
