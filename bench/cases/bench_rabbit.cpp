// The Rabbit case assembled from examples/pocketing/pocketing.vasm and run on one kernel into memory: the
// figure behind issue 6's "assembles and runs in ≤ 1 s, not counting file writing".
#include "assembler/assembler.h"
#include "peripherals/setpoint.h"
#include "vm/machine.h"

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace {

using namespace vepro;

// Counts the setpoints and drops them: the run without any output cost.
class CountingSink : public periph::SetpointSink {
 public:
  void write(const periph::SetpointBlock& block) override { setpoints += block.size(); }
  uint64_t setpoints = 0;
};

std::string case_dir() {
  const char* dir = std::getenv("VEPRO_RABBIT_DIR");
  return dir ? dir : std::string(VEPRO_SOURCE_DIR) + "/out/rabbit";
}

void BM_RabbitAssembleAndRun(benchmark::State& state) {
  const std::string dir = case_dir();
  if (!std::filesystem::exists(dir + "/layout.vasm")) {
    state.SkipWithError(("no case data in " + dir + ": run ./scripts/main.sh first, or set VEPRO_RABBIT_DIR").c_str());
    return;
  }
  const std::string program = std::string(VEPRO_SOURCE_DIR) + "/examples/pocketing/pocketing.vasm";
  assembler::Options assembly;
  assembly.include_dirs = {dir};
  vm::MachineOptions one_kernel;
  one_kernel.kernels = 1;
  uint64_t setpoints = 0;
  for (auto _ : state) {
    assembler::Result assembled = assembler::assemble_file(program, assembly);
    if (!assembled.ok()) {
      state.SkipWithError("the Rabbit program does not assemble: run vepro asm on it to see why");
      return;
    }
    CountingSink sink;
    vm::Machine machine(std::move(*assembled.program), sink, one_kernel);
    const vm::RunResult result = machine.run();
    if (result.fault) {
      state.SkipWithError("the Rabbit program faulted: run it with vepro run to see why");
      return;
    }
    setpoints = sink.setpoints;
  }
  state.counters["setpoints"] = static_cast<double>(setpoints);
}
BENCHMARK(BM_RabbitAssembleAndRun)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
