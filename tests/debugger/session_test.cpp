// The debugger's schedule and undo against the VM itself: the same stream as `vepro run`, backstep that restores
// every kernel's state and the DCU output, traces equal to `vepro run --trace`, and the expression language.
#include <gtest/gtest.h>

#include <sstream>

#include "debugger/expression.h"
#include "debugger/tracer.h"
#include "programs.h"
#include "vm/machine.h"

using namespace vepro;
using namespace vepro::debugger;
using namespace vepro::debugger::testing;

namespace {

// Everything a view shows that an undo must restore.
struct State {
  std::vector<std::vector<int32_t>> registers;
  std::vector<std::optional<size_t>> upcoming;
  std::vector<uint64_t> steps;
  std::vector<uint64_t> curves;
  periph::SetpointBlock output;
  uint32_t plc = 0;
  bool operator==(const State&) const = default;
};

State state_of(Session& s) {
  State st;
  for (int k = 0; k < s.machine().kernel_count(); ++k) {
    const vm::Kernel& kernel = s.machine().kernel(k);
    st.upcoming.push_back(s.stepper().upcoming(k));
    st.steps.push_back(kernel.steps());
    if (!kernel.has_registers()) continue;
    auto r = kernel.registers().r_values(0, periph::kRegisterCount);
    st.registers.emplace_back(r.begin(), r.end());
    for (int c = 0; c < kernel.registers().curve_count(); ++c) st.curves.push_back(curve_fingerprint(kernel.registers().c(c)));
  }
  st.output = s.output();
  st.plc = s.machine().plc().word();
  return st;
}

vm::RunResult run_on_vm(const object::Program& p, periph::MemorySink& sink) {
  vm::MachineOptions o;
  o.threaded = false;
  vm::Machine machine(p, sink, o);
  return machine.run();
}

TEST(Session, ContinueGivesTheStreamOfVeproRun) {
  for (auto [name, at_least] : {std::pair{"thesis", 100000u}, std::pair{"calls", 20u}}) {
    object::Program p = program(name);
    periph::MemorySink expected(static_cast<int>(p.config.dim));
    vm::RunResult reference = run_on_vm(p, expected);
    ASSERT_FALSE(reference.fault) << reference.fault->message();
    Session session(p, options());
    EXPECT_EQ(session.resume().reason, Stop::Reason::kEnded) << name;
    EXPECT_EQ(session.output(), expected.stream) << name;
    EXPECT_EQ(session.stepper().result().instructions, reference.instructions) << name;
    EXPECT_GT(session.output().size(), at_least) << name;
  }
}

TEST(Session, BackstepThenStepReturnsToTheSameState) {
  Session session(program("table5-5"), options());
  session.step(40);  // into the first rounds: the auxiliary kernels have run
  for (int k : {0, 2}) {
    session.select_kernel(k);
    session.step(9);
    State before = state_of(session);
    uint64_t executed = session.executed();
    EXPECT_EQ(session.backstep(5), 5u);
    EXPECT_LT(session.executed(), executed);
    EXPECT_NE(state_of(session), before) << "kernel " << k;
    session.step(5);
    EXPECT_EQ(state_of(session), before) << "kernel " << k;
  }
}

TEST(Session, BackstepPastTheStartIsAFreshSession) {
  Session session(program("calls"), options());
  State fresh = state_of(session);
  session.step(30);
  EXPECT_FALSE(session.output().size() == 0);
  EXPECT_EQ(session.backstep(1000), 30u);
  EXPECT_EQ(state_of(session), fresh);
  EXPECT_EQ(session.executed(), 0u);
}

TEST(Session, BackstepUndoesTheSetpointsOfAnOut) {
  Session session(program("calls"), options());
  const vm::Code& code = session.machine().code();
  size_t out = 0;
  while (code.text(out) != "OUT C(2)") ++out;
  ASSERT_EQ(session.until(code.address(out)).reason, Stop::Reason::kUntil);
  size_t before = session.output().size();
  session.step(1);
  EXPECT_GT(session.output().size(), before);
  session.backstep(1);
  EXPECT_EQ(session.output().size(), before);
}

TEST(Session, TraceOfAContinueEqualsVeproRunTrace) {
  object::Program p = program("table5-5");
  std::ostringstream run_trace;
  periph::MemorySink sink(static_cast<int>(p.config.dim));
  vm::RunResult r = run_traced(p, sink, {}, run_trace);
  ASSERT_FALSE(r.fault);
  const std::string path = ::testing::TempDir() + "debugger_session_trace.txt";
  {
    Session session(p, options());
    session.trace_on(path);
    session.resume();
    session.trace_off();
    EXPECT_EQ(session.output(), sink.stream);
  }
  const std::string traced = read_text(path);
  EXPECT_EQ(traced, run_trace.str());
  uint64_t instructions = 0;
  for (uint64_t n : r.instructions) instructions += n;
  EXPECT_EQ(static_cast<uint64_t>(std::count(traced.begin(), traced.end(), '\n')), instructions);
}

TEST(Session, FaultInAnAuxiliaryKernelStopsThere) {
  Session session(program("fault"), options());
  Stop stop = session.resume();
  EXPECT_EQ(stop.reason, Stop::Reason::kFault);
  EXPECT_EQ(stop.kernel, 1);
  stop = session.resume();  // kernel 0 meets it at its WAI
  EXPECT_EQ(stop.reason, Stop::Reason::kFault);
  EXPECT_EQ(stop.kernel, 0);
  EXPECT_EQ(session.resume().reason, Stop::Reason::kEnded);
  ASSERT_TRUE(session.stepper().fault());
  EXPECT_EQ(session.stepper().fault()->kernel, 1);
  EXPECT_EQ(session.stepper().fault()->kind, periph::FaultKind::kCurve);
}

int64_t eval(const std::string& text, Session& session) {
  return Expression::parse(text, session.symbols()).evaluate(session.context());
}

TEST(Expression, OperatorsAndOperands) {
  Session session(program("calls"), options());
  session.step(4);  // PLC loaded, n = 0
  EXPECT_EQ(eval("1 + 2 * 3", session), 7);
  EXPECT_EQ(eval("(1 + 2) * 3", session), 9);
  EXPECT_EQ(eval("-7 / 2", session), -3);
  EXPECT_EQ(eval("1 < 2 && 2 <= 2 && 3 > 2 && 3 >= 3 && 1 != 2 && !(1 == 2)", session), 1);
  EXPECT_EQ(eval("0 || 0", session), 0);
  EXPECT_EQ(eval("b1010 + 0x10", session), 26);
  EXPECT_EQ(eval("@0xC + @(0xC + 8)", session), 10);
  EXPECT_EQ(eval("XS + @8", session), 20) << "an EQU reads the word at its address, as in VEPRO operands";
  EXPECT_EQ(eval("Loop", session), session.symbols().find("Loop")->value);
  EXPECT_EQ(eval("LI + OE + ZF", session), 2);
  EXPECT_EQ(eval("P", session), 385895968);
  EXPECT_EQ(eval("PC", session), session.symbols().find("Loop")->value);
  EXPECT_EQ(eval("R(4) == n", session), 1);
}

TEST(Expression, MistakesAreExplained) {
  Session session(program("calls"), options());
  auto error = [&](const std::string& text) {
    try {
      eval(text, session);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error("dept"), "column 1: no symbol, register or flag 'dept' (did you mean 'depth'?)");
  EXPECT_EQ(error("1 +"), "column 4: expected an operand");
  EXPECT_EQ(error("(1"), "column 3: expected ')'");
  EXPECT_EQ(error("4 / 0"), "division by zero");
  EXPECT_EQ(error("K1.n"), "kernel 1 has not started a round: it has no registers yet");
  EXPECT_EQ(error("K20.n"), "kernel 20 does not exist: the machine has kernels 0..15");
  EXPECT_EQ(error("foo"), "column 1: no symbol, register or flag 'foo'") << "no far-fetched suggestion";
  EXPECT_EQ(error("R(1023 + 1)"), "R(1024) is outside R(0)..R(1023)");
}

}  // namespace
