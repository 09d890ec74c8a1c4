// The debugger's schedule and undo against the VM itself: the same stream as `vepro run`, backstep that restores
// every kernel's state and the DCU output, traces equal to `vepro run --trace`, and the expression language.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <sstream>

#include "debugger/expression.h"
#include "debugger/tracer.h"
#include "debugger/views.h"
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

// Runs `session` on to its end, which must give the stream `vepro run` makes of program `name`.
void expect_ends_as_vepro_run(Session& session, const char* name) {
  EXPECT_EQ(session.resume().reason, Stop::Reason::kEnded);
  const object::Program p = program(name);
  periph::MemorySink expected(static_cast<int>(p.config.dim));
  run_on_vm(p, expected);
  EXPECT_EQ(session.output(), expected.stream);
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

SessionOptions checkpointed(std::chrono::nanoseconds interval, uint64_t instructions, size_t budget) {
  SessionOptions o = options();
  o.checkpoints.interval = interval;
  o.checkpoints.instructions = instructions;
  o.checkpoints.budget_bytes = budget;
  return o;
}

// Commands in several kernels, the state after each; backsteps to each point must give that state again,
// whether the replay starts from the beginning, from a checkpoint after every instruction, or from the few
// a tiny memory budget leaves.
TEST(Session, BackstepFromACheckpointEqualsAReplayFromTheStart) {
  const std::chrono::hours never(1000);
  for (SessionOptions o : {checkpointed(never, UINT64_MAX, SIZE_MAX), checkpointed(std::chrono::nanoseconds(0), 1, SIZE_MAX),
                           checkpointed(std::chrono::nanoseconds(0), 1, 2'000'000), options()}) {
    Session session(program("table5-5"), o);
    std::vector<std::pair<uint64_t, State>> points;
    auto mark = [&] { points.emplace_back(session.executed(), state_of(session)); };
    mark();
    for (int round = 0; round < 2; ++round)
      for (int k : {0, 2, 4, 0, 1}) {
        session.select_kernel(k);
        session.step(7);
        mark();
      }
    session.select_kernel(0);
    EXPECT_GT(session.output().size(), 0u);
    if (o.checkpoints.instructions == 1) {
      EXPECT_GT(session.checkpoints().count(), 1u);
    }
    if (o.checkpoints.budget_bytes == 2'000'000) {
      EXPECT_LE(session.checkpoints().bytes(), 2'000'000u);
    }
    // Kernel 0's instructions one at a time back to the start: every recorded point is passed on the way.
    size_t next = points.size() - 1;
    while (session.executed() > 0) {
      while (next > 0 && points[next].first > session.executed()) --next;
      if (points[next].first == session.executed()) {
        EXPECT_EQ(state_of(session), points[next].second) << "at " << points[next].first;
      }
      session.backstep(1);
    }
    EXPECT_EQ(state_of(session), points.front().second);
    // From a restored checkpoint the rest of the program is the one `vepro run` makes.
    session.step(60);
    session.backstep(10);
    expect_ends_as_vepro_run(session, "table5-5");
  }
}

// Kernel 0 waits in WAI while the auxiliary kernels run their round: one `step` of it runs them all, and one
// backstep takes them all back.
TEST(Session, StepThenBackstepIsAnIdentityWhileTheKernelWaits) {
  Session session(program("table5-5"), options());
  const vm::Code& code = session.machine().code();
  size_t wai = 0;
  while (code[wai].in.op != isa::Op::WAI_N) ++wai;
  ASSERT_EQ(session.until(code.address(wai)).reason, Stop::Reason::kUntil);
  session.select_kernel(0);
  State before = state_of(session);
  uint64_t executed = session.executed();
  session.step(1);
  EXPECT_GT(session.executed(), executed + 1) << "the auxiliary kernels ran while kernel 0 waited";
  EXPECT_EQ(session.backstep(1), 1u);
  EXPECT_EQ(session.executed(), executed);
  EXPECT_EQ(state_of(session), before);
  EXPECT_GT(session.last_undo().by_kernel[2], 0u) << "the message names the other kernels' undone instructions";
}

TEST(Session, BackstepOfAKernelThatNeverRanIsRefused) {
  Session session(program("table5-5"), options());
  session.step(3);
  session.select_kernel(3);
  uint64_t executed = session.executed();
  EXPECT_THROW(session.backstep(1), std::invalid_argument);
  EXPECT_EQ(session.executed(), executed) << "nothing undone";
}

// An auxiliary kernel's breakpoint, watch and fault select that kernel, as GDB's current thread follows a stop.
TEST(Session, TheSelectedKernelFollowsTheStop) {
  Session session(program("table5-5"), options());
  const vm::Code& code = session.machine().code();
  session.add_breakpoint(code.address(*code.block(2)), std::nullopt, "BGN 2");
  Stop stop = session.resume();
  ASSERT_EQ(stop.reason, Stop::Reason::kBreakpoint);
  EXPECT_EQ(stop.kernel, 2);
  EXPECT_EQ(session.kernel(), 2);
  session.remove_all();
  session.select_kernel(0);
  session.add_watch(4, Expression::parse("R(0)", session.symbols()), "R(0)");
  stop = session.resume();
  ASSERT_EQ(stop.reason, Stop::Reason::kWatch);
  EXPECT_EQ(session.kernel(), stop.kernel);

  Session faulty(program("fault"), options());
  ASSERT_EQ(faulty.resume().reason, Stop::Reason::kFault);
  EXPECT_EQ(faulty.kernel(), 1);
}

// `until` a line of another kernel's block stops when that kernel gets there (it used to run to the end).
TEST(Session, UntilIntoAnotherKernelsBlockStopsThere) {
  Session session(program("table5-5"), options());
  const vm::Code& code = session.machine().code();
  Stop stop = session.until(code.address(*code.block(3) + 1));
  ASSERT_EQ(stop.reason, Stop::Reason::kUntil);
  EXPECT_EQ(stop.kernel, 3);
  EXPECT_EQ(session.kernel(), 3);
  EXPECT_EQ(session.stepper().upcoming(3), *code.block(3) + 1);
}

// Ctrl-C during a backstep's replay: it stops where it got to, says so, and the session goes on from there.
TEST(Session, AnInterruptStopsABackstepsReplay) {
  const std::chrono::hours never(1000);
  Session session(program("table5-5"), checkpointed(never, UINT64_MAX, SIZE_MAX));  // a replay from the start
  session.step(50);
  std::atomic<bool> interrupt{true};  // as if Ctrl-C came at once
  session.set_interrupt(&interrupt);
  EXPECT_EQ(session.backstep(1), 50u) << "the replay did not get past the start: all of kernel 0's are undone";
  EXPECT_TRUE(session.last_undo().interrupted);
  EXPECT_FALSE(interrupt) << "the interrupt was taken";
  EXPECT_EQ(session.executed(), 0u);
  session.set_interrupt(nullptr);
  expect_ends_as_vepro_run(session, "table5-5");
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

// The message of the error `text` is refused with, or "no error".
std::string error_of(const std::string& text, Session& session) {
  try {
    eval(text, session);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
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
  auto error = [&](const std::string& text) { return error_of(text, session); };
  EXPECT_EQ(error("dept"), "column 1: no symbol, register or flag 'dept' (did you mean 'depth'?)");
  EXPECT_EQ(error("1 +"), "column 4: expected an operand");
  EXPECT_EQ(error("(1"), "column 3: expected ')'");
  EXPECT_EQ(error("4 / 0"), "division by zero");
  EXPECT_EQ(error("K1.n"), "kernel 1 has not started a round: it has no registers yet");
  EXPECT_EQ(error("K20.n"), "kernel 20 does not exist: the machine has kernels 0..15");
  EXPECT_EQ(error("foo"), "column 1: no symbol, register or flag 'foo'") << "no far-fetched suggestion";
  EXPECT_EQ(error("R(1023 + 1)"), "R(1024) is outside R(0)..R(1023)");
  EXPECT_EQ(error("C(99999999999)[0]"), "column 3: C(99999999999) is outside C(0)..C(1023)");
  EXPECT_EQ(error("18446744073709551616"), "column 1: number too large: more than 64 bits");
}

// `regs all --json` lists every R register, `regs --json` those the text view shows; `out N --json` is
// written row by row and must be the document out_json makes.
TEST(Views, JsonOfRegsAllAndOfTheOutput) {
  Session session(program("calls"), options());
  session.resume();
  Debugger debugger(session);
  std::ostringstream all, some;
  debugger.execute("regs all --json", all);
  debugger.execute("regs --json", some);
  EXPECT_EQ(nlohmann::json::parse(all.str())["R"].size(), 1023u);
  EXPECT_LT(nlohmann::json::parse(some.str())["R"].size(), 20u);
  for (size_t n : {size_t{0}, size_t{1}, size_t{3}, size_t{1000000}}) {
    std::ostringstream out;
    debugger.execute("out " + std::to_string(n) + " --json", out);
    EXPECT_EQ(out.str(), out_json(session, n).dump(2) + "\n") << n;
  }
}

// `regs --json` carries the call stack as `bt` prints it: at Lift, called from Cut, called from Loop.
TEST(Views, RegsJsonHoldsTheCallStack) {
  Session session(program("calls"), options());
  Debugger debugger(session);
  std::ostringstream ignored, json;
  debugger.execute("break Lift", ignored);
  debugger.execute("continue", ignored);
  debugger.execute("regs --json", json);
  const nlohmann::json stack = nlohmann::json::parse(json.str())["stack"];
  ASSERT_EQ(stack.size(), 3u) << stack.dump();
  EXPECT_EQ(stack[0]["label"], "Lift");
  EXPECT_EQ(stack[1]["label"], "Cut+40");
  EXPECT_EQ(stack[2]["label"], "Loop");
  EXPECT_EQ(stack[0]["where"], "calls.vasm:35");
  EXPECT_EQ(stack[0]["address"], 0x1b0);
}

TEST(Expression, SixtyFourBitLiteralsAndWrappingArithmetic) {
  Session session(program("calls"), options());
  EXPECT_EQ(eval("0x7fffffffffffffff", session), INT64_MAX);
  EXPECT_EQ(eval("9223372036854775807", session), INT64_MAX);
  EXPECT_EQ(eval("0xffffffffffffffff", session), -1) << "the 64 bits as two's complement";
  EXPECT_EQ(eval("b" + std::string(64, '1'), session), -1);
  EXPECT_EQ(eval("0x7fffffffffffffff + 1", session), INT64_MIN);
  EXPECT_EQ(eval("(0 - 0x7fffffffffffffff - 1) / -1", session), INT64_MIN);
  EXPECT_EQ(eval("-(0 - 0x7fffffffffffffff - 1)", session), INT64_MIN);
}

// Deep nesting used to overflow the stack (SIGSEGV); now it is refused at a depth no program needs.
TEST(Expression, DeepNestingIsRefusedNotACrash) {
  Session session(program("calls"), options());
  auto error = [&](const std::string& text) { return error_of(text, session); };
  const std::string too_deep = "the expression nests deeper than 256 levels";
  EXPECT_NE(error(std::string(3800, '(') + "1" + std::string(3800, ')')).find(too_deep), std::string::npos);
  for (char op : {'-', '!', '@'})
    EXPECT_NE(error(std::string(100000, op) + "1").find(too_deep), std::string::npos) << op;
  std::string chain = "1";
  for (int i = 0; i < 100000; ++i) chain += "+1";
  EXPECT_NE(error(chain).find("more than 2000 operators and operands"), std::string::npos);
  EXPECT_EQ(eval(std::string(100, '(') + "7" + std::string(100, ')'), session), 7) << "ordinary nesting still works";
  EXPECT_EQ(eval(std::string(60, '-') + "7", session), 7);
  // The commands that parse expressions report it as an error line.
  Debugger debugger(session);
  for (const char* command : {"print ", "watch ", "break if ", "break Loop if "}) {
    std::ostringstream out;
    debugger.execute(std::string(command) + std::string(100000, '!') + "1", out);
    EXPECT_NE(out.str().find("error: "), std::string::npos) << command << out.str();
    EXPECT_NE(out.str().find(too_deep), std::string::npos) << command << out.str();
  }
}

}  // namespace
