// Assembler throughput: assembles a generated 1,000,000-line program held in memory and prints lines/s.
#include "assembler/assembler.h"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <algorithm>
#include <string>

namespace {

// A program in the style of the thesis listings: declarations, names, labels, loops, compound operands, comments.
std::string generate(size_t lines) {
  std::string s;
  s.reserve(lines * 32);
  s += "        DIM 3\n        NCR 16\n";
  for (int k = 0; k < 8; ++k) s += "E" + std::to_string(k) + "      EQU " + std::to_string(4 * k) + "      ; memory word\n";
  for (int k = 0; k < 8; ++k) s += "D" + std::to_string(k) + "      DEF R(" + std::to_string(k + 1) + ")\n";
  s += "        ORG 0x10000\n";
  size_t n = 18;
  for (size_t block = 0; n < lines - 1; ++block) {
    const std::string label = "L" + std::to_string(block);
    const std::string body[] = {
        label + ":  MOV     D1,E2           ; load a word",
        "        ADD     D2,D3",
        "        MOV     C(2.1),E4,0,3999 ; memory range",
        "        MOV     D5,C(1.1),D4    ; element",
        "        GCO     C(2),D5",
        "        OUT     C(0)",
        "; a comment line",
        "        ADD     D2,E3*5",
        "        INC     D4",
        "        CMP     D4,100",
        "        BNE     " + label,
        "",
    };
    for (const std::string& line : body) {
      if (n >= lines - 1) break;
      s += line;
      s += '\n';
      ++n;
    }
  }
  s += "        END\n";
  return s;
}

}  // namespace

int main() {
  constexpr size_t kLines = 1'000'000;
  const std::string source = generate(kLines);
  // Wall time depends on what else the machine runs; process CPU time is what the assembler costs.
  double best_wall = 0, best_cpu = 0;
  size_t words = 0;
  for (int run = 0; run < 5; ++run) {
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpu_start = std::clock();
    const vepro::assembler::Result r = vepro::assembler::assemble(source, "bench.vasm");
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
    if (!r.ok()) {
      std::fprintf(stderr, "bench_assembler: the generated program does not assemble: %s\n",
                   r.diagnostics.empty() ? "?" : vepro::assembler::format(r.diagnostics.front()).c_str());
      return 1;
    }
    words = r.program->code.size();
    std::printf("run %d: %zu lines, %zu code words: wall %.3f s = %.2f M lines/s, cpu %.3f s = %.2f M lines/s\n", run + 1, kLines, words,
                seconds, kLines / seconds / 1e6, cpu_seconds, kLines / cpu_seconds / 1e6);
    best_wall = std::max(best_wall, kLines / seconds);
    best_cpu = std::max(best_cpu, kLines / cpu_seconds);
  }
  std::printf("assembler: best %.2f M lines/s wall, %.2f M lines/s cpu (target >= 1 M lines/s)\n", best_wall / 1e6, best_cpu / 1e6);
  return 0;
}
