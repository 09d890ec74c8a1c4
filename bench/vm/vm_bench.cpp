// VM speed: instructions/s of a scalar loop, setpoints/s of OUT into memory, Table 5-5 against Table 5-3.
#include <benchmark/benchmark.h>

#include <cstring>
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

object::Program thesis(const std::string& name, uint32_t sil) {
  auto r = assembler::assemble_file(std::string(VEPRO_EXAMPLES) + "/thesis/" + name);
  if (!r.ok()) throw std::runtime_error(name + " does not assemble");
  object::Program p = vm::testing::with_thesis_memory(*r.program, 50);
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

// GCO dominates: SIL is coarse so that the DCU has little to do. Wall time: the parallel speed-up is the point.
void BM_Thesis(benchmark::State& state, const char* name, bool threaded) {
  object::Program p = thesis(name, 20000);
  vm::MachineOptions options;
  options.threaded = threaded;
  options.safe_z_register = 6;
  for (auto _ : state) {
    periph::MemorySink sink(3);
    vm::Machine machine(p, sink, options);
    vm::RunResult r = machine.run();
    if (r.fault) state.SkipWithError(r.fault->message().c_str());
    benchmark::DoNotOptimize(sink.stream.size());
  }
}
BENCHMARK_CAPTURE(BM_Thesis, table5_3_one_kernel, "table5-3.vasm", false)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Thesis, table5_5_five_kernels_threaded, "table5-5.vasm", true)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
