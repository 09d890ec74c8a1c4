// VM speed: instructions/s of a scalar loop, setpoints/s of OUT into memory, Table 5-5 against Table 5-3
// over base curves of 1000 and 5000 points.
#include <benchmark/benchmark.h>

#include <malloc.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "assembler/assembler.h"
#include "thesis_data.h"
#include "vm/machine.h"

using namespace vepro;

namespace {

object::Program assemble(const std::string& source) {
  auto r = assembler::assemble(source, "bench.vasm");
  if (!r.ok()) throw std::runtime_error("benchmark program does not assemble");
  return *r.program;
}

// A thesis listing over `points` base-curve points (see resized_thesis_source).
object::Program thesis(const std::string& name, int points, uint32_t sil) {
  std::ifstream in(std::string(VEPRO_EXAMPLES) + "/thesis/" + name);
  std::stringstream text;
  text << in.rdbuf();
  if (!in) throw std::runtime_error(name + " is not readable");
  auto r = assembler::assemble(vm::testing::resized_thesis_source(text.str(), points), name);
  if (!r.ok()) throw std::runtime_error(name + " does not assemble for " + std::to_string(points) + " points");
  object::Program p = vm::testing::with_thesis_memory(*r.program, 50, points);
  p.config.sil = sil;
  return p;
}

// Copies every block into one reused buffer: the stream lands in memory without growing it.
class MemoryBuffer : public periph::SetpointSink {
 public:
  void write(const periph::SetpointBlock& b) override {
    axes.resize(b.axes.size());
    std::memcpy(axes.data(), b.axes.data(), b.axes.size() * sizeof(int32_t));
    plc.assign(b.plc.begin(), b.plc.end());
    flags.assign(b.flags.begin(), b.flags.end());
    rows += b.size();
  }
  std::vector<int32_t> axes;
  std::vector<uint32_t> plc;
  std::vector<uint8_t> flags;
  uint64_t rows = 0;
};

void BM_ScalarLoop(benchmark::State& state) {
  object::Program p = assemble(R"(
        DIM 3
        ORG 0x0
        MOV R(1), 0
        MOV R(2), 0
Loop:   INC R(1)
        ADD R(2), R(1)
        CMP R(1), 10000000
        BNE Loop
        END
)");
  uint64_t instructions = 0;
  for (auto _ : state) {
    MemoryBuffer sink;
    vm::Machine machine(p, sink);
    vm::RunResult r = machine.run();
    if (r.fault) state.SkipWithError(r.fault->message().c_str());
    instructions += r.instructions[0];
  }
  state.counters["instructions/s"] = benchmark::Counter(static_cast<double>(instructions), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ScalarLoop)->Unit(benchmark::kMillisecond);  // one thread: CPU time, robust to a loaded machine

void BM_OutStreaming(benchmark::State& state) {
  constexpr int kPoints = 1'000'000;
  object::Program p = assemble(R"(
        DIM 3
        SIL 100000000
Curve   EQU 0x0
        ORG 0x400000                  ; after the 4,000,000 bytes of the curve
        SLI
        SOE
        MOV C(2.1), Curve, 0, 3999999
        MOV C(2.2), Curve, 0, 3999999
        MOV R(4), 10
Loop:   OUT C(2)                      ; a million unit steps, then one rapid back to the start
        DEC R(4)
        SGN R(4)
        BNE Loop
        END
)");
  object::Segment curve{0, {}};
  for (int i = 0; i < kPoints; ++i) curve.words.push_back(static_cast<uint32_t>(i));
  p.memory.insert(p.memory.begin(), curve);
  uint64_t setpoints = 0;
  for (auto _ : state) {
    state.PauseTiming();
    MemoryBuffer sink;
    auto machine = std::make_unique<vm::Machine>(p, sink);
    state.ResumeTiming();
    vm::RunResult r = machine->run();
    if (r.fault) state.SkipWithError(r.fault->message().c_str());
    setpoints += r.setpoints;
  }
  state.counters["setpoints/s"] = benchmark::Counter(static_cast<double>(setpoints), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_OutStreaming)->Unit(benchmark::kMillisecond);

// GCO dominates: SIL is coarse so that the DCU has little to do, and the stream lands in a reused buffer.
// Wall time: the parallel speed-up is the point. The argument is the number of base-curve points.
void BM_Thesis(benchmark::State& state, const char* name, bool threaded) {
  object::Program p = thesis(name, static_cast<int>(state.range(0)), 20000);
  vm::MachineOptions options;
  options.threaded = threaded;
  options.safe_z_register = 6;
  for (auto _ : state) {
    MemoryBuffer sink;
    vm::Machine machine(p, sink, options);
    vm::RunResult r = machine.run();
    if (r.fault) state.SkipWithError(r.fault->message().c_str());
    benchmark::DoNotOptimize(sink.rows);
  }
}
BENCHMARK_CAPTURE(BM_Thesis, table5_3_one_kernel, "table5-3.vasm", false)
    ->Arg(1000)->Arg(5000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Thesis, table5_5_five_kernels_threaded, "table5-5.vasm", true)
    ->Arg(1000)->Arg(5000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  // Keep freed memory in the process. By default glibc hands the top of the main thread's heap back to the
  // kernel whenever AMOBS frees its segment grid, so every GCO on the main thread page-faults the grid in
  // again, while GCOs on the auxiliary threads reuse their arenas: Table 5-3 against Table 5-5 would then
  // measure the allocator, not the kernels (docs/vm.md gives both).
  if (!std::getenv("VEPRO_BENCH_DEFAULT_MALLOC")) {
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    mallopt(M_MMAP_THRESHOLD, 1 << 25);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
