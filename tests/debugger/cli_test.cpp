// `vepro debug` and `vepro run --trace` as a user runs them: a script file, a pipe, and a person typing at a
// pseudo-terminal (line editing, history recall), each checked against what the session must print.
#include <gtest/gtest.h>

#include <optional>

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "debugger/tracer.h"
#include "object/vbin.h"
#include "programs.h"

using namespace vepro;
using namespace vepro::debugger::testing;

namespace {

const std::string kWork = ::testing::TempDir() + "vepro_debugger_cli/";

// The frozen Table 5-5 with the thesis data, as a .vbin file.
std::string thesis_vbin() {
  std::filesystem::create_directories(kWork);
  const std::string path = kWork + "table5-5.vbin", part = path + "." + std::to_string(getpid());
  std::vector<std::byte> bytes = object::write(program("table5-5"));
  std::ofstream(part, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  std::filesystem::rename(part, path);  // at once: tests running in parallel may be reading it
  return path;
}

// Runs a shell command; its stdout, and the exit status in `status`.
std::string run(const std::string& command, int& status) {
  FILE* pipe = popen(command.c_str(), "r");
  EXPECT_NE(pipe, nullptr);
  std::string out;
  char buf[4096];
  for (size_t n; (n = fread(buf, 1, sizeof buf, pipe)) > 0;) out.append(buf, n);
  status = pclose(pipe);
  return out;
}

TEST(DebugCli, ScriptFileAndPipeGiveTheExpectedTranscript) {
  const std::string vbin = thesis_vbin();
  const std::string expected = read_text(kScripts + "/thesis.expected");
  const std::string debug = std::string(VEPRO) + " debug " + vbin + " --source-dir " + kPrograms;
  int status = -1;
  EXPECT_EQ(run("cd " + kWork + " && " + debug + " --script " + kScripts + "/thesis.dbg", status), expected);
  EXPECT_EQ(status, 0);
  EXPECT_EQ(run("cd " + kWork + " && " + debug + " < " + kScripts + "/thesis.dbg", status), expected);
  EXPECT_EQ(status, 0);
}

TEST(DebugCli, AScriptRunsOnPastARefusedCommandAndExitsWithAnInputError) {
  int status = -1;
  const std::string transcript =
      run("printf 'bogus\\nstep 3\\n' | " + std::string(VEPRO) + " debug " + thesis_vbin() + " 2>/dev/null", status);
  EXPECT_NE(transcript.find("error: unknown command 'bogus'"), std::string::npos) << transcript;
  EXPECT_NE(transcript.find("(vdb) step 3"), std::string::npos) << transcript;
  EXPECT_EQ(WEXITSTATUS(status), 1);
}

TEST(DebugCli, UnreadableInputIsAnInputError) {
  int status = -1;
  run(std::string(VEPRO) + " debug /nonexistent.vbin 2>/dev/null", status);
  EXPECT_EQ(WEXITSTATUS(status), 1);
  run(std::string(VEPRO) + " debug " + thesis_vbin() + " --script /nonexistent.dbg 2>/dev/null", status);
  EXPECT_EQ(WEXITSTATUS(status), 1);
}

TEST(RunCli, TraceIsTheDebuggersAndTheStreamIsUnchanged) {
  const std::string vbin = thesis_vbin();
  int status = -1;
  run(std::string(VEPRO) + " run " + vbin + " -o " + kWork + "plain.csv 2>/dev/null", status);
  ASSERT_EQ(status, 0);
  run(std::string(VEPRO) + " run " + vbin + " -o " + kWork + "traced.csv --trace " + kWork + "run-trace.txt 2>/dev/null", status);
  ASSERT_EQ(status, 0);
  EXPECT_EQ(read_text(kWork + "traced.csv"), read_text(kWork + "plain.csv"));
  std::ostringstream trace;
  periph::MemorySink sink(3);
  debugger::run_traced(program("table5-5"), sink, {}, trace);
  EXPECT_EQ(read_text(kWork + "run-trace.txt"), trace.str());
  run(std::string(VEPRO) + " run " + vbin + " -o " + kWork + "x.csv --trace /nonexistent/dir/t.txt 2>/dev/null", status);
  EXPECT_EQ(WEXITSTATUS(status), 1);
}

std::string test_name() { return ::testing::UnitTest::GetInstance()->current_test_info()->name(); }

// A terminal with `vepro debug` in it: type keys, read what the screen shows.
class Terminal {
 public:
  // HOME is a folder of the test's own, so the history file (~/.vepro_history) starts as `home` holds it.
  explicit Terminal(const std::string& vbin, const std::string& home = kWork + "home-" + test_name(),
                    std::vector<std::string> options = {}) {
    std::filesystem::create_directories(home);
    std::vector<std::string> args{"vepro", "debug", vbin, "--source-dir", kPrograms};
    args.insert(args.end(), options.begin(), options.end());
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_ = forkpty(&fd_, nullptr, nullptr, nullptr);
    if (pid_ == 0) {
      setenv("TERM", "xterm", 1);
      setenv("HOME", home.c_str(), 1);
      execv(VEPRO, argv.data());
      _exit(127);
    }
  }
  ~Terminal() {
    if (pid_ > 0 && !exited_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (fd_ >= 0) close(fd_);
  }
  bool started() const { return pid_ > 0; }
  void type(const std::string& keys) { ASSERT_EQ(write(fd_, keys.data(), keys.size()), static_cast<ssize_t>(keys.size())); }
  // Reads until `text` has appeared on the screen since the last call; false if the program stops first. The
  // generous limit only keeps a broken build from hanging the suite.
  bool wait_for(const std::string& text, int seconds = 120) {
    auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
    while (screen_.find(text, seen_) == std::string::npos) {
      if (std::chrono::steady_clock::now() > give_up) return false;
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, 200) <= 0) continue;
      char buf[4096];
      ssize_t n = read(fd_, buf, sizeof buf);
      if (n <= 0) return false;
      screen_.append(buf, static_cast<size_t>(n));
    }
    seen_ = screen_.find(text, seen_) + text.size();
    return true;
  }
  int exit_status() {
    int status = -1;
    waitpid(pid_, &status, 0);
    exited_ = true;
    return status;
  }
  // The exit status if the program ends within `seconds` (reading what it prints meanwhile), else none.
  std::optional<int> exit_within(int seconds) {
    auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
    for (;;) {
      int status = -1;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        exited_ = true;
        drain();
        return status;
      }
      if (std::chrono::steady_clock::now() > give_up) return std::nullopt;
      drain();
    }
  }
  void type_if_running(const std::string& keys) {
    if (!exited_) [[maybe_unused]] ssize_t n = write(fd_, keys.data(), keys.size());
  }
  const std::string& screen() const { return screen_; }

 private:
  void drain() {
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, 100) <= 0) return;
    char buf[4096];
    ssize_t n = read(fd_, buf, sizeof buf);
    if (n > 0) screen_.append(buf, static_cast<size_t>(n));
  }

  int fd_ = -1;
  pid_t pid_ = -1;
  bool exited_ = false;
  std::string screen_;
  size_t seen_ = 0;
};

TEST(DebugCli, APersonTypesASessionAtATerminal) {
  std::filesystem::remove(kWork + "home-" + test_name() + "/.vepro_history");
  Terminal t(thesis_vbin());
  ASSERT_TRUE(t.started());
  ASSERT_TRUE(t.wait_for("(vdb) ")) << t.screen();
  // A typo mended with backspace: "brek" -> "bre" -> "break ...".
  t.type("brek\x7f" "ak table5-5.vasm:94\r");
  ASSERT_TRUE(t.wait_for("breakpoint 1 at 0x")) << t.screen();
  t.type("cont\t\r");  // Tab completes the only command that begins so
  ASSERT_TRUE(t.wait_for("breakpoint 1 (table5-5.vasm:94) hit by kernel 2")) << t.screen();
  t.type("kernel 2\r");
  ASSERT_TRUE(t.wait_for("kernel 2 at")) << t.screen();
  t.type("watch Y\r");
  ASSERT_TRUE(t.wait_for("watch 2: Y in kernel 2 = ")) << t.screen();
  t.type("step 3\r");  // ADD Y,DeltaY*2 is three instructions: R(0) := DeltaY, R(0) *= 2, Y += R(0)
  ASSERT_TRUE(t.wait_for("watch 2 (Y in kernel 2): 0 -> 2000")) << t.screen();
  t.type("delete 2\r");
  ASSERT_TRUE(t.wait_for("deleted 2")) << t.screen();
  // Up-arrow twice recalls "step 3" from the history: the three instructions of `MOV r,K0.C(1.1),i-2`.
  t.type("\x1b[A\x1b[A\r");
  ASSERT_TRUE(t.wait_for("GCO C(2),r")) << t.screen();
  t.type("step\r");
  ASSERT_TRUE(t.wait_for("TIC 2")) << t.screen();
  t.type("curve C(0)\r");
  ASSERT_TRUE(t.wait_for("C(0) of kernel 2: x,z ")) << t.screen();
  t.type("backstep\r");
  ASSERT_TRUE(t.wait_for("undid 1 instruction of kernel 2")) << t.screen();
  t.type("curve C(0)\r");
  ASSERT_TRUE(t.wait_for("C(0) of kernel 2: empty")) << t.screen();
  // An empty line repeats the last command.
  t.type("\r");
  ASSERT_TRUE(t.wait_for("C(0) of kernel 2: empty")) << t.screen();
  t.type("regs\r");
  ASSERT_TRUE(t.wait_for("LI=1 OE=1")) << t.screen();
  t.type("quit\r");
  EXPECT_EQ(t.exit_status(), 0) << t.screen();
}

// Ctrl-C at the prompt cancels the line typed so far and the session goes on; Ctrl-D ends it with a newline.
TEST(DebugCli, CtrlCCancelsTheLineAndCtrlDQuits) {
  Terminal t(thesis_vbin());
  ASSERT_TRUE(t.wait_for("(vdb) ")) << t.screen();
  // libedit takes a Ctrl-C that lands between two reads at its next read: press it again until the line goes.
  t.type("wher");
  ASSERT_TRUE(t.wait_for("wher")) << t.screen();
  bool cancelled = false;
  for (int tries = 0; tries < 30 && !cancelled; ++tries) {
    t.type("\x03");
    cancelled = t.wait_for("^C\r\n(vdb) ", 2);
  }
  ASSERT_TRUE(cancelled) << t.screen();
  t.type("where\r");  // not "wherwhere": the cancelled text is gone
  ASSERT_TRUE(t.wait_for("kernel 0 at ")) << t.screen();
  ASSERT_TRUE(t.wait_for("(vdb) ")) << t.screen();
  cancelled = false;  // on an empty line too
  for (int tries = 0; tries < 30 && !cancelled; ++tries) {
    t.type("\x03");
    cancelled = t.wait_for("^C\r\n(vdb) ", 2);
  }
  ASSERT_TRUE(cancelled) << t.screen();
  t.type("print 6*7\r");
  ASSERT_TRUE(t.wait_for("6*7 = 42")) << t.screen();
  ASSERT_TRUE(t.wait_for("(vdb) ")) << t.screen();
  // Ctrl-D ends the session; pressed again if the line editor was between reads when it came.
  std::optional<int> status;
  for (int tries = 0; tries < 30 && !status; ++tries) {
    t.type_if_running("\x04");
    status = t.exit_within(2);
  }
  ASSERT_TRUE(status) << t.screen();
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0) << t.screen();
  EXPECT_TRUE(t.screen().ends_with("\n")) << t.screen();
}

// An endless loop as a .vbin.
std::string spin_vbin() {
  std::filesystem::create_directories(kWork);
  auto r = assembler::assemble("        ORG 0x100\nSpin:   JMP Spin\n        END\n", "spin.vasm", {});
  EXPECT_TRUE(r.ok());
  const std::string path = kWork + "spin.vbin";
  std::vector<std::byte> bytes = object::write(*r.program);
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  return path;
}

// A test program as a .vbin in the work folder.
std::string vbin_of(const std::string& name) {
  std::filesystem::create_directories(kWork);
  const std::string path = kWork + name + ".vbin";
  std::vector<std::byte> bytes = object::write(program(name));
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  return path;
}

// Runs `command` (through the shell, which execs it): its stdout, exit status and peak resident memory in KiB.
struct Measured {
  std::string out;
  int status = -1;
  long peak_kib = 0;
};
Measured measure(const std::string& command) {
  const std::string out_path = kWork + "measured-" + std::to_string(getpid()) + ".txt";
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0 || dup2(fd, STDOUT_FILENO) < 0) _exit(126);
    execl("/bin/sh", "sh", "-c", ("exec " + command).c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  Measured m;
  rusage usage{};
  EXPECT_EQ(wait4(pid, &m.status, 0, &usage), pid);
  m.peak_kib = usage.ru_maxrss;
  m.out = read_text(out_path);
  std::filesystem::remove(out_path);
  return m;
}

// Issue 28: an endless `continue` with a 64 MiB checkpoint budget stays under the budget plus 64 MiB of
// resident memory (the program, the VM, the allocator), every other checkpoint dropped as it goes; and a
// backstep after that thinning still lands on the right state. The step limit ends the endless loop: 40 million
// instructions: a checkpoint of the 16 kernels' state every 65536 of them at first, far more than 64 MiB of them
// (the undone fault is the step limit's, whose instruction never ran).
TEST(DebugCli, AnEndlessContinueStaysInsideTheCheckpointBudget) {
#ifdef __SANITIZE_ADDRESS__
  GTEST_SKIP() << "AddressSanitizer's shadow memory and freed-memory quarantine are part of the process's RSS";
#endif
  const std::string script = kWork + "endless.dbg";
  std::ofstream(script) << "continue\nbackstep 3\nprint R(4)\nwhere\nstep 2\nprint R(4)\n";
  const Measured m = measure(std::string(VEPRO) + " debug " + vbin_of("forever") + " --checkpoint-memory 64 --max-steps 40000000 --script " +
                             script + " --source-dir " + kPrograms);
  EXPECT_TRUE(WIFEXITED(m.status) && WEXITSTATUS(m.status) == 0) << m.out;
  EXPECT_NE(m.out.find("faulted: "), std::string::npos) << m.out;  // the step limit
  // Kernel 0 ran INC R(4), JMP Loop 20 million times; three instructions back it stands before the last INC.
  EXPECT_NE(m.out.find("(vdb) print R(4)\nR(4) = 19999999 (0x1312cff)\n"), std::string::npos) << m.out;
  EXPECT_NE(m.out.find("undid 2 instructions of kernel 0, and the fault of kernel 0 (its instruction never ran)"), std::string::npos) << m.out;
  EXPECT_NE(m.out.find("<Loop> forever.vasm:3: INC R(4)"), std::string::npos) << m.out;
  EXPECT_NE(m.out.find("(vdb) step 2\n"), std::string::npos) << m.out;
  EXPECT_TRUE(m.out.ends_with("R(4) = 20000000 (0x1312d00)\n")) << m.out;
  std::cout << "peak resident memory " << m.peak_kib / 1024 << " MiB\n";
  EXPECT_LT(m.peak_kib, (64 + 64) * 1024);
}

// What pressing Ctrl-C (every 2 s) did: `text` appeared, or the line editor still held the command's line and
// cancelled it ("^C" and a fresh prompt: the command never ran), or neither.
enum class Interrupted { kText, kLineCancelled, kNothing };
Interrupted interrupt_until(Terminal& t, const std::string& text) {
  for (int tries = 0; tries < 60; ++tries) {
    t.type("\x03");
    if (t.wait_for(text, 2)) return Interrupted::kText;
    if (t.screen().ends_with("^C\r\n(vdb) ")) return Interrupted::kLineCancelled;
  }
  return Interrupted::kNothing;
}

// Types `command` and presses Ctrl-C until `text` appears, typing the command again whenever the Ctrl-C came
// before it started: no timing is assumed.
Interrupted run_and_interrupt(Terminal& t, const std::string& command, const std::string& text) {
  Interrupted result = Interrupted::kLineCancelled;
  for (int attempt = 0; attempt < 20 && result == Interrupted::kLineCancelled; ++attempt) {
    t.type(command + "\r");
    if (!t.wait_for(command + "\r\n")) return Interrupted::kNothing;
    result = interrupt_until(t, text);
  }
  return result;
}

// Ctrl-C stops a `continue` of an endless loop, and a backstep's long replay (no checkpoints: from the
// start); the session goes on.
TEST(DebugCli, CtrlCInterruptsARunningCommandAndABackstep) {
  Terminal t(spin_vbin(), kWork + "home-" + test_name(), {"--checkpoint-memory", "0"});
  ASSERT_TRUE(t.wait_for("(vdb) ")) << t.screen();
  ASSERT_EQ(run_and_interrupt(t, "continue", "interrupted"), Interrupted::kText) << t.screen();
  ASSERT_TRUE(t.wait_for("(vdb) ")) << t.screen();
  // Millions of instructions to undo (the Ctrl-C may have stopped `continue` before its first one); their
  // replay takes a while: should one finish before the Ctrl-C, try again.
  t.type("step 20000000\r");
  ASSERT_TRUE(t.wait_for("step 20000000\r\n")) << t.screen();
  ASSERT_TRUE(t.wait_for("(vdb) ")) << t.screen();
  bool stopped = false;
  for (int attempt = 0; attempt < 10 && !stopped; ++attempt) {
    ASSERT_EQ(run_and_interrupt(t, "backstep", "undid "), Interrupted::kText) << t.screen();
    ASSERT_TRUE(t.wait_for("(vdb) ")) << t.screen();
    stopped = t.screen().find("(interrupted: the replay stopped early)") != std::string::npos;
  }
  EXPECT_TRUE(stopped) << t.screen();
  t.type("where\r");
  ASSERT_TRUE(t.wait_for("<Spin>")) << t.screen();
  t.type("quit\r");
  EXPECT_EQ(t.exit_status(), 0) << t.screen();
}

// The history is kept in $HOME/.vepro_history: the next session recalls the last one's commands.
TEST(DebugCli, HistoryIsKeptBetweenSessions) {
  const std::string home = kWork + "history-home";
  std::filesystem::remove_all(home);
  {
    Terminal t(thesis_vbin(), home);
    ASSERT_TRUE(t.wait_for("(vdb) ")) << t.screen();
    t.type("print 6*7\r");
    ASSERT_TRUE(t.wait_for("6*7 = 42")) << t.screen();
    t.type("quit\r");
    EXPECT_EQ(t.exit_status(), 0) << t.screen();
  }
  EXPECT_NE(read_text(home + "/.vepro_history").find("6*7"), std::string::npos);  // libedit writes a space as \\040
  Terminal t(thesis_vbin(), home);
  ASSERT_TRUE(t.wait_for("(vdb) ")) << t.screen();
  t.type("\x1b[A\x1b[A\r");  // quit, then print 6*7
  ASSERT_TRUE(t.wait_for("6*7 = 42")) << t.screen();
  t.type("quit\r");
  EXPECT_EQ(t.exit_status(), 0) << t.screen();
}

}  // namespace
