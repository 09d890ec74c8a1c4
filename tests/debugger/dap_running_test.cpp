// vepro dap while a command runs: every request answered within 100 ms during an endless continue, a `next`
// over a call that never returns and a reverse continue; pause, terminate, restart and disconnect stop the run
// within 100 ms, the server ends within 1 s of the client closing; breakpoints on a kernel's first line.
#include <gtest/gtest.h>

#include "dap_client.h"
#include "programs.h"

using namespace vepro::debugger::testing;
using namespace std::chrono_literals;

namespace {

// The bound for an answer while the program runs. A sanitizer's instrumentation makes every VM step 5-15x slower
// (a reverse continue's stop under TSan measured 300-350 ms), so its builds allow five times as long: still far
// below a wait for the run, which never ends here.
constexpr std::chrono::milliseconds kAnswer{VEPRO_SANITIZED ? 500 : 100};

const std::string kForever = kPrograms + "/forever.vasm";

// Launched, stopped on entry, then `command` sent: its response awaited (the run goes on on the worker).
void launch_and_run(DapClient& c, const std::string& program, const std::string& command, json launch = json::object()) {
  c.request("initialize", {{"adapterID", "vepro"}});
  launch["program"] = program;
  launch["stopOnEntry"] = true;
  launch["maxSteps"] = 0;  // no limit: only the client can stop it
  ASSERT_TRUE(c.request("launch", launch)["success"]);
  c.request("configurationDone");
  EXPECT_EQ(c.event("stopped", 0)["body"]["reason"], "entry");
  ASSERT_TRUE(c.request(command, {{"threadId", 0}})["success"]);
}

// Sends a request and returns its response, asserting it came within kAnswer.
json timed(DapClient& c, const std::string& command, json arguments = nullptr) {
  const int seq = c.send(command, std::move(arguments));
  const size_t i = c.await([seq](const json& m) { return m["type"] == "response" && m["request_seq"] == seq; });
  EXPECT_LE(c.latency(i), kAnswer) << command;
  return c.message(i);
}

// The stopped or terminated event after message `from`, asserting it came within kAnswer of the last request.
json timed_end(DapClient& c, size_t from) {
  const size_t i = c.await(run_ended, from);
  EXPECT_LE(c.latency(i), kAnswer) << c.message(i);
  return c.message(i);
}

}  // namespace

TEST(DapRunning, AnswersEveryRequestDuringAnEndlessContinue) {
  DapClient c;
  launch_and_run(c, kForever, "continue");
  const json threads = timed(c, "threads");
  ASSERT_TRUE(threads["success"]);
  EXPECT_EQ(threads["body"]["threads"].size(), 1u);
  const json stack = timed(c, "stackTrace", {{"threadId", 0}});
  ASSERT_TRUE(stack["success"]) << stack;
  EXPECT_EQ(stack["body"]["stackFrames"][0]["name"], "kernel 0 (running)");
  const json evaluated = timed(c, "evaluate", {{"expression", "R(4)"}, {"context", "watch"}});
  EXPECT_FALSE(evaluated["success"]);
  EXPECT_EQ(evaluated["message"], "the program is running: pause it to evaluate an expression or run a command");
  const json scopes = timed(c, "scopes", {{"frameId", 0}});
  EXPECT_FALSE(scopes["success"]);
  EXPECT_EQ(scopes["message"], "the program is running: pause it first (scopes needs a stopped program)");
  EXPECT_FALSE(timed(c, "next", {{"threadId", 0}})["success"]);  // one command at a time

  size_t from = c.seen();
  EXPECT_TRUE(timed(c, "pause", {{"threadId", 0}})["success"]);
  EXPECT_EQ(timed_end(c, from)["body"]["reason"], "pause");
  EXPECT_TRUE(c.request("evaluate", {{"expression", "R(4) > 0"}})["success"]);  // stopped: answered again

  ASSERT_TRUE(c.request("continue", {{"threadId", 0}})["success"]);
  from = c.seen();
  EXPECT_TRUE(timed(c, "terminate")["success"]);
  EXPECT_EQ(timed_end(c, from)["event"], "terminated");  // the run stopped without a stopped event
  EXPECT_TRUE(c.request("disconnect")["success"]);
  EXPECT_EQ(c.finish(), 0) << c.log();
}

TEST(DapRunning, RestartAndDisconnectStopARunningContinue) {
  DapClient c;
  launch_and_run(c, kForever, "continue");
  size_t from = c.seen();
  EXPECT_TRUE(timed(c, "restart")["success"]);
  const json entry = timed_end(c, from);
  EXPECT_EQ(entry["body"]["reason"], "entry");  // stopOnEntry holds for the restarted program
  EXPECT_EQ(c.request("evaluate", {{"expression", "R(4)"}})["body"]["result"], "0");
  ASSERT_TRUE(c.request("continue", {{"threadId", 0}})["success"]);
  EXPECT_TRUE(timed(c, "disconnect")["success"]);
  EXPECT_EQ(c.finish(), 0) << c.log();
}

// The client closes the connection mid-run (an editor killed): the server stops the run and ends.
TEST(DapRunning, TheServerEndsWithinASecondOfTheClientClosing) {
  DapClient c;
  launch_and_run(c, kForever, "continue");
  EXPECT_TRUE(c.request("threads")["success"]);  // the run has begun
  const auto closed = Clock::now();
  EXPECT_EQ(c.finish(), 0) << c.log();
  EXPECT_LE(Clock::now() - closed, 1s);
}

// A step that never ends (`next` over a JSR whose subroutine loops forever): pause stops it.
TEST(DapRunning, PauseStopsALineStepThatNeverEnds) {
  DapClient c;
  launch_and_run(c, kPrograms + "/spin.vasm", "next");
  EXPECT_TRUE(timed(c, "threads")["success"]);
  EXPECT_EQ(timed(c, "stackTrace", {{"threadId", 0}})["body"]["stackFrames"][0]["name"], "kernel 0 (running)");
  const size_t from = c.seen();
  EXPECT_TRUE(timed(c, "pause", {{"threadId", 0}})["success"]);
  EXPECT_EQ(timed_end(c, from)["body"]["reason"], "pause");
  // In the subroutine (INC or JMP), or still on the JSR when the pause came before the worker's first step (a
  // loaded machine): either way stopped where the program stands, not after the step.
  const json stack = c.request("stackTrace", {{"threadId", 0}});
  const json& top = stack["body"]["stackFrames"][0];
  EXPECT_TRUE(top["name"].get<std::string>().starts_with("Spin") || top["line"] == 3) << stack;
  EXPECT_EQ(c.finish(), 0) << c.log();
}

// Reverse continue replays the whole history: it is interruptible too, and leaves a consistent session.
TEST(DapRunning, PauseStopsAReverseContinue) {
  // A long history: two million steps, ended by the step limit (an exception stop).
  DapClient d;
  d.request("initialize", {{"adapterID", "vepro"}});
  d.request("launch", {{"program", kForever}, {"maxSteps", 2'000'000}});
  d.request("configurationDone");
  EXPECT_EQ(d.event("stopped", 0)["body"]["reason"], "exception");  // the step limit
  ASSERT_TRUE(d.request("reverseContinue", {{"threadId", 0}})["success"]);
  const size_t from = d.seen();
  EXPECT_TRUE(timed(d, "threads")["success"]);
  EXPECT_TRUE(timed(d, "pause", {{"threadId", 0}})["success"]);
  const size_t i = d.await(run_ended, from - 1);
  // Either the pause stopped the replay, or the replay had ended before it came; both stop in time.
  if (d.message(i)["body"]["reason"] == "pause") EXPECT_LE(d.latency(i), kAnswer);
  const json r4 = d.request("evaluate", {{"expression", "R(4)"}});
  EXPECT_TRUE(r4["success"]) << r4;
  const json back = d.request("stepBack", {{"threadId", 0}});  // the history still works from there
  if (back["success"]) d.await(run_ended, d.seen() - 1);
  d.request("disconnect");
  EXPECT_EQ(d.finish(), 0) << d.log();
}

// Issue 28: a breakpoint on kernel 2's first line stops every round, `next` moves on, stepBack comes back (with
// a stopped event), and a stepBack with nothing to undo is refused rather than answered success without one.
TEST(DapKernels, BreaksStepsAndStepsBackOnAKernelsFirstLine) {
  const std::string parallel = VEPRO_EXAMPLES "/vm/parallel.vasm";
  DapClient c;
  c.request("initialize", {{"adapterID", "vepro"}});
  ASSERT_TRUE(c.request("launch", {{"program", parallel}})["success"]);
  const json set = c.request("setBreakpoints", {{"source", {{"path", parallel}}}, {"breakpoints", {{{"line", 42}}}}});
  ASSERT_TRUE(set["body"]["breakpoints"][0]["verified"]) << set;
  const size_t start = c.seen();
  c.request("configurationDone");
  json stop = c.message(c.await(run_ended, start));
  EXPECT_EQ(stop["body"]["reason"], "breakpoint");
  EXPECT_EQ(stop["body"]["threadId"], 2);
  auto line = [&](int thread) { return c.request("stackTrace", {{"threadId", thread}})["body"]["stackFrames"][0]["line"]; };
  EXPECT_EQ(line(2), 42);
  size_t from = c.seen();
  ASSERT_TRUE(c.request("next", {{"threadId", 2}})["success"]);
  EXPECT_EQ(c.message(c.await(run_ended, from))["body"]["reason"], "step");
  EXPECT_EQ(line(2), 43);
  from = c.seen();
  ASSERT_TRUE(c.request("stepBack", {{"threadId", 2}})["success"]);
  stop = c.message(c.await(run_ended, from));
  EXPECT_EQ(stop["body"]["reason"], "step");
  EXPECT_EQ(stop["body"]["threadId"], 2);
  EXPECT_EQ(line(2), 42);
  const json nothing = c.request("stepBack", {{"threadId", 2}});
  EXPECT_FALSE(nothing["success"]);
  EXPECT_EQ(nothing["message"], "kernel 2 has executed no instruction: nothing to step back over");
  // The next pass starts kernel 2's round again: the breakpoint stops it there again.
  from = c.seen();
  c.request("continue", {{"threadId", 2}});
  stop = c.message(c.await(run_ended, from));
  EXPECT_EQ(stop["body"]["reason"], "breakpoint");
  EXPECT_EQ(stop["body"]["threadId"], 2);
  EXPECT_EQ(c.request("evaluate", {{"expression", "r"}, {"frameId", 2000}})["body"]["result"], "-4000");  // the second pass: -1000 - 3000
  c.request("disconnect");
  EXPECT_EQ(c.finish(), 0) << c.log();
}

// A breakpoint on the program's first line stops a launch that does not stop on entry.
TEST(DapKernels, BreaksOnTheProgramsFirstInstruction) {
  DapClient c;
  c.request("initialize", {{"adapterID", "vepro"}});
  c.request("launch", {{"program", kForever}, {"maxSteps", 1000}});
  const json set = c.request("setBreakpoints", {{"source", {{"path", kForever}}}, {"breakpoints", {{{"line", 3}}}}});
  ASSERT_TRUE(set["body"]["breakpoints"][0]["verified"]) << set;
  const size_t from = c.seen();
  c.request("configurationDone");
  EXPECT_EQ(c.message(c.await(run_ended, from))["body"]["reason"], "breakpoint");
  EXPECT_EQ(c.request("evaluate", {{"expression", "R(4)"}})["body"]["result"], "0");
  c.request("disconnect");
  EXPECT_EQ(c.finish(), 0) << c.log();
}
