// Backstep timings of a debugging session on a .vbin (docs/design/debugger.md): one backstep at several points of
// the program, replayed from the nearest checkpoint and, for comparison, from the start; checkpoint memory.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <vector>

#include "debugger/session.h"
#include "object/vbin.h"

using namespace vepro;
using Clock = std::chrono::steady_clock;

namespace {

double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// Runs the program to its end, then at each fraction of its instructions (counted from the end) times one
// backstep of kernel 0.
void measure(const object::Program& program, debugger::CheckpointOptions checkpoints, const char* title) {
  debugger::SessionOptions options;
  options.checkpoints = checkpoints;
  debugger::Session session(program, options);
  Clock::time_point t = Clock::now();
  session.resume();
  const double run = ms_since(t);
  const uint64_t total = session.executed();
  std::printf("%s: continue to the end %.0f ms, %llu instructions, %zu setpoints; %zu checkpoints, %.1f MiB\n", title, run,
              static_cast<unsigned long long>(total), session.output().size(), session.checkpoints().count(),
              static_cast<double>(session.checkpoints().bytes()) / (1 << 20));
  for (double at : {1.0, 0.75, 0.5, 0.25, 0.05}) {
    auto target = static_cast<uint64_t>(static_cast<double>(total) * at);
    if (session.executed() > target + 1) session.backstep(session.executed() - target - 1);  // get there (untimed)
    t = Clock::now();
    session.backstep(1);
    std::printf("  backstep 1 at instruction %7llu (%3.0f%%): %8.2f ms, %zu setpoints left\n",
                static_cast<unsigned long long>(session.executed() + 1), at * 100, ms_since(t), session.output().size());
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: debugger_bench JOB.vbin   (e.g. the Rabbit pocket job, docs/design/debugger.md)\n");
    return 2;
  }
  std::ifstream in(argv[1], std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "debugger_bench: error: cannot read %s\n", argv[1]);
    return 1;
  }
  std::vector<char> raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::byte> bytes(raw.size());
  for (size_t i = 0; i < raw.size(); ++i) bytes[i] = static_cast<std::byte>(raw[i]);
  auto loaded = object::read(bytes);
  if (!loaded) {
    std::fprintf(stderr, "debugger_bench: error: %s: %s\n", argv[1], loaded.error().message().c_str());
    return 1;
  }
  const object::Program& program = loaded.value();
  measure(program, {}, "checkpoints (default)");
  debugger::CheckpointOptions none;
  none.interval = std::chrono::hours(1000);
  none.instructions = UINT64_MAX;
  measure(program, none, "no checkpoints (replay from the start)");
  return 0;
}
