// VM speed: instructions/s of a scalar loop, setpoints/s of OUT into memory, the parallel rewrites of Table
// 5-3 against it over base curves of 1000 and 5000 points.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "amobs/keep_memory.h"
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
object::Program thesis(const std::string& name, int points, uint32_t sil, vm::testing::OffsetTable table) {
  std::ifstream in(std::string(VEPRO_EXAMPLES) + "/thesis/" + name);
  std::stringstream text;
  text << in.rdbuf();
  if (!in) throw std::runtime_error(name + " is not readable");
  auto r = assembler::assemble(vm::testing::resized_thesis_source(text.str(), points), name);
  if (!r.ok()) throw std::runtime_error(name + " does not assemble for " + std::to_string(points) + " points");
  object::Program p = vm::testing::with_thesis_memory(*r.program, 50, points, table);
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
// Wall time: the parallel speed-up is the point. Arguments: base-curve points; offset table (0 sawtooth,
// 1 ramp: vm::testing::OffsetTable). Each round of a parallel program lasts as long as its dearest GCO, and
// a GCO's cost grows with its radius (0.02 to 4 ms over the sawtooth's 0..300 counts at 5000 points).
void BM_Thesis(benchmark::State& state, const char* name, bool threaded) {
  auto table = state.range(1) ? vm::testing::OffsetTable::kRamp : vm::testing::OffsetTable::kSawtooth;
  object::Program p = thesis(name, static_cast<int>(state.range(0)), 20000, table);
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
void thesis_arguments(benchmark::internal::Benchmark* b) {
  b->ArgNames({"points", "ramp"});
  for (int ramp : {1, 0})
    for (int points : {1000, 5000}) b->Args({points, ramp});
  b->Unit(benchmark::kMillisecond)->UseRealTime();
}
BENCHMARK_CAPTURE(BM_Thesis, table5_3_one_kernel, "table5-3.vasm", false)->Apply(thesis_arguments);
BENCHMARK_CAPTURE(BM_Thesis, table5_5_five_kernels, "table5-5.vasm", true)->Apply(thesis_arguments);
BENCHMARK_CAPTURE(BM_Thesis, two_kernels, "table5-5-two-kernels.vasm", true)->Apply(thesis_arguments);

}  // namespace

int main(int argc, char** argv) {
  // As the vepro command does (amobs/keep_memory.h): with glibc's defaults every GCO on the main thread
  // page-faults its working memory in afresh while the auxiliary threads' arenas keep theirs, and Table 5-3
  // against Table 5-5 would measure the allocator. VEPRO_BENCH_DEFAULT_MALLOC=1 keeps the defaults.
  if (!std::getenv("VEPRO_BENCH_DEFAULT_MALLOC")) amobs::keep_freed_memory();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
