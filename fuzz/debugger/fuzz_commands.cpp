// Fuzzes the debugger's command language: any command lines over a small two-kernel program give output or an
// "error:" line, never a crash or a hang.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>

#include "assembler/assembler.h"
#include "debugger/commands.h"

namespace {

// Subroutines, the PLC and events (as tests/debugger/programs/calls.vasm), a round of kernel 1 that offsets a
// square, and K1.-qualified reads: every kind of view and stop has something to show.
constexpr const char* kSource = R"(
        DIM 2
        SIL 5
        NCR 4
XS      EQU 0x0
YS      EQU 0x14
        DATA XS, 0, 400, 400, 0, 0
        DATA YS, 0, 0, 400, 400, 0
X       DEF R(1)
Y       DEF R(2)
n       DEF R(4)
depth   DEF R(5)
r       DEF R(6)
        ORG 0x100
        SLI
        SOE
        PLC 385895968
        MOV C(2.1), XS, 0, 19
        MOV C(2.2), YS, 0, 19
        MOV n, 0
        MOV r, 50
Loop:   STA 1
        JSR Cut
        WAI
        OUT K1.C(0)
        INC n
        CMP n, 3
        BNE Loop
        EVE 7
        MOV X, 0
        MOV Y, 0
        CLC C(0)
        OUT C(0)
        END

Cut:    JSR Lift
        OUT C(2)
        RTS

Lift:   MOV depth, n
        ADD depth, 100
        RTS

        BGN 1
        ADD r, n
        GCO C(2), r
        TIC 1
        END 1
)";

const vepro::object::Program& program() {
  static const vepro::object::Program p = [] {
    auto r = vepro::assembler::assemble(kSource, "fuzz.vasm");
    if (!r.ok()) throw std::logic_error("the fuzz program does not assemble");
    return *r.program;
  }();
  return p;
}

constexpr size_t kMaxInput = 4096;
constexpr int kMaxLines = 48;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > kMaxInput) return 0;
  vepro::debugger::SessionOptions options;
  options.machine.kernels = 2;
  options.machine.max_steps = 20000;  // the program needs about 200: a runaway loop ends at the limit
  vepro::debugger::Session session(program(), options);
  vepro::debugger::Debugger debugger(session);
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  std::ostringstream out;
  int lines = 0;
  for (std::string line; std::getline(in, line) && ++lines <= kMaxLines;) {
    // `trace on FILE` and `save breakpoints FILE` would write wherever the input says, `source FILE` read
    // any file; they have their own tests.
    const size_t first = line.find_first_not_of(" \t");
    if (first != std::string::npos)
      if (line.compare(first, 5, "trace") == 0 || line.compare(first, 4, "save") == 0 || line.compare(first, 6, "source") == 0)
        continue;
    if (!debugger.execute(line, out)) break;
  }
  return 0;
}
