// Bounded work and output of `vepro`: --max-setpoints, SIGINT/SIGTERM mid-output, --max-memory, job folders
// written whole, and file errors that say why.
#include "tests/support/cli_fixture.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <sstream>
#include <thread>
#include <vector>

namespace fs = std::filesystem;
using vepro::testing::CliRun;

namespace {

// A program that emits setpoints for ever: OUT of a three-point curve, again and again.
constexpr const char* kEndlessOut =
    "        DIM 3\n"
    "Pts     EQU 0x0\n"
    "        DATA Pts, 1, 2, 3\n"
    "        ORG 0x100\n"
    "        SOE\n"
    "        MOV C(2.1), Pts, 0, 11\n"
    "loop:   OUT C(2)\n"
    "        JMP loop\n";

constexpr const char* kSquare =
    "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"20mm\" height=\"20mm\" viewBox=\"0 0 20 20\">"
    "<rect x=\"2\" y=\"2\" width=\"16\" height=\"16\"/></svg>\n";

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

size_t fields(const std::string& row) { return static_cast<size_t>(std::count(row.begin(), row.end(), ',')) + 1; }

class Bounded : public vepro::testing::CliFixture {
 protected:
  Bounded() : CliFixture("vepro_bounded_") {}
  CliRun run(const std::string& args) const { return run_binary(VEPRO_BINARY, args); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  fs::path endless_program() {
    write("endless.vasm", kEndlessOut);
    EXPECT_EQ(run("asm " + path("endless.vasm") + " -o " + path("endless.vbin")).exit_code, 0);
    return dir_ / "endless.vbin";
  }

  // Starts `vepro args` (stderr into err.txt), waits until `output` has data, sends `signal` and returns the exit
  // status. A child that outlives a minute after the signal is killed and the test fails.
  int interrupt(const std::vector<std::string>& args, const fs::path& output, int signal) {
    const pid_t child = fork();
    if (child == 0) {
      const int err = ::open(path("err.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(err, STDERR_FILENO);
      std::vector<char*> argv{const_cast<char*>(VEPRO_BINARY)};
      for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      ::execv(VEPRO_BINARY, argv.data());
      ::_exit(127);
    }
    std::error_code ec;
    while (!(fs::exists(output, ec) && fs::file_size(output, ec) > 100000)) {
      int status = 0;
      if (::waitpid(child, &status, WNOHANG) == child) return -1;  // ended before the signal
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ::kill(child, signal);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(1);
    int status = 0;
    while (::waitpid(child, &status, WNOHANG) != child) {
      if (std::chrono::steady_clock::now() > deadline) {
        ::kill(child, SIGKILL);
        ::waitpid(child, &status, 0);
        ADD_FAILURE() << "vepro did not end after the signal";
        return -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  // No `.NAME.vepro-*` folder left beside the outputs.
  bool no_staging_left() const {
    for (const auto& entry : fs::directory_iterator(dir_))
      if (entry.path().filename().string().find(".vepro-") != std::string::npos) return false;
    return true;
  }
};

TEST_F(Bounded, RunStopsAtMaxSetpointsWithWholeRows) {
  const fs::path program = endless_program();
  const CliRun r = run("run " + program.string() + " -o " + path("s.csv") + " --max-setpoints 5000");
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_NE(r.err.find("more than 5000 setpoints (--max-setpoints"), std::string::npos) << r.err;
  const std::string csv = read("s.csv");
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.back(), '\n');
  const std::vector<std::string> rows = lines_of(csv);
  ASSERT_EQ(rows.size(), 5001u);  // the header and exactly the limit
  EXPECT_EQ(fields(rows.back()), fields(rows.front()));
  EXPECT_EQ(rows.back().substr(0, 5), "4999,");
}

TEST_F(Bounded, SigintDuringRunWritesWholeRowsAndSaysHowFar) {
  const fs::path program = endless_program();
  const int code = interrupt({"run", program.string(), "-o", path("s.csv"), "--max-setpoints", "0", "--max-steps", "0"}, dir_ / "s.csv", SIGINT);
  EXPECT_EQ(code, 130);
  const std::string err = read("err.txt");
  EXPECT_NE(err.find("interrupted by SIGINT after "), std::string::npos) << err;
  EXPECT_NE(err.find(" setpoints and "), std::string::npos) << err;
  const std::string csv = read("s.csv");
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.back(), '\n');
  const std::vector<std::string> rows = lines_of(csv);
  EXPECT_EQ(fields(rows.back()), fields(rows.front())) << rows.back();
  // The count printed is the rows written.
  EXPECT_NE(err.find("after " + std::to_string(rows.size() - 1) + " setpoints"), std::string::npos) << err;
}

TEST_F(Bounded, SigtermDuringDy10DecodeEndsOnAWholeRow) {
  write("in.csv", "x\n0\n1000\n-5000\n7\n");
  ASSERT_EQ(run("dy10 encode " + path("in.csv") + " -o " + path("in.dy10")).exit_code, 0);
  // 2^31 rows per sample at feed 1: far longer than the test waits.
  const int code = interrupt({"dy10", "decode", path("in.dy10"), "-o", path("out.csv"), "--feed-const", "1", "--f-max", "2147483647"},
                             dir_ / "out.csv", SIGTERM);
  EXPECT_EQ(code, 143);
  const std::string err = read("err.txt");
  EXPECT_NE(err.find("interrupted by SIGTERM after "), std::string::npos) << err;
  const std::string csv = read("out.csv");
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.back(), '\n');
  EXPECT_EQ(csv.substr(0, 2), "y\n");  // a bare image has one axis, named y
}

TEST_F(Bounded, JobFolderIsReplacedWholeAndOtherFoldersAreNot) {
  const std::string svg = write("square.svg", kSquare).string();
  const std::string job = " --tool-diameter 3 --depth 1 -o ";
  ASSERT_EQ(run("pocket " + svg + job + path("job")).exit_code, 0);
  write("job/stale.txt", "from an older job");
  ASSERT_EQ(run("pocket " + svg + job + path("job")).exit_code, 0);
  EXPECT_FALSE(fs::exists(dir_ / "job" / "stale.txt"));
  EXPECT_TRUE(fs::exists(dir_ / "job" / "stream.csv"));
  // A folder of the user's is never deleted or written into.
  fs::create_directory(dir_ / "mine");
  write("mine/precious.txt", "keep");
  CliRun r = run("pocket " + svg + job + path("mine"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("not a vepro job folder"), std::string::npos) << r.err;
  EXPECT_EQ(read("mine/precious.txt"), "keep");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_ / "mine"), fs::directory_iterator()), 1);
  // A missing parent is not made.
  r = run("pocket " + svg + job + path("missing/deep/job"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("No such file or directory"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "missing"));
  EXPECT_TRUE(no_staging_left());
}

TEST_F(Bounded, PocketOverTheMemoryBudgetIsRefusedBeforeAnyWork) {
  const std::string pocket = "pocket " + write("square.svg", kSquare).string() + " -o " + path("job") + " --tool-diameter 3 --depth 1 ";
  CliRun r = run(pocket + "--stepover 0.001mm --size 1000");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("more than --max-memory 4294967296"), std::string::npos) << r.err;
  r = run(pocket + "--max-memory 100000");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "job"));
  EXPECT_TRUE(no_staging_left());
}

TEST_F(Bounded, FinishOverTheMemoryBudgetIsRefusedBeforeAnyWork) {
  write("profile.csv", "x,z\n0,-2\n10,-1\n20,-3\n40,-2\n");
  const std::string finish = "finish " + path("profile.csv") + " -o " + path("job") + " --tool-diameter 6 --length 40 ";
  CliRun r = run(finish + "--stepover 0.001");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--max-memory"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("40001 passes"), std::string::npos) << r.err;
  // The same sweep fits when the budget allows it; a small one refuses a sweep the default allows.
  r = run(finish + "--stepover 1 --max-memory 1000");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "job"));
  EXPECT_TRUE(no_staging_left());
  r = run(finish + "--stepover 1");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  // A stock top below the profile names the option, not a bug.
  r = run(finish + "--stepover 1 --stock-top -50");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--stock-top -50"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("bug"), std::string::npos) << r.err;
}

TEST_F(Bounded, FileErrorsSayWhy) {
  fs::create_directory(dir_ / "folder");
  const std::string folder = path("folder"), missing = path("missing");
  for (const std::string& command : {"run " + folder + " -o " + path("s.csv"), "dy10 decode " + folder + " -o " + path("d.csv"),
                                     "dy10 info " + folder, "pocket " + folder + " -o " + path("j") + " --tool-diameter 3 --depth 1",
                                     "upload 127.0.0.1:1 " + folder, "asm " + folder + " -o " + path("a.vbin")}) {
    const CliRun r = run(command);
    EXPECT_EQ(r.exit_code, 1) << command << '\n' << r.err;
    EXPECT_NE(r.err.find("Is a directory"), std::string::npos) << command << '\n' << r.err;
  }
  for (const std::string& command : {"run " + missing + " -o " + path("s.csv"), "dy10 info " + missing, "gcode " + missing + " -o " + path("g.ngc")}) {
    const CliRun r = run(command);
    EXPECT_EQ(r.exit_code, 1) << command << '\n' << r.err;
    EXPECT_NE(r.err.find("No such file or directory"), std::string::npos) << command << '\n' << r.err;
  }
  // Outputs too: a missing folder on the way, a directory in place of a file.
  write("s.csv", "t,x,y,z,plc,rapid,event\n0,0,0,5000,0,0,\n1,1000,0,5000,0,1,\n");
  for (const std::string& command : {"plot " + path("s.csv") + " -o " + missing + "/p.svg", "gcode " + path("s.csv") + " -o " + missing + "/g.ngc",
                                     "view " + path("s.csv") + " -o " + missing + "/v.html"}) {
    const CliRun r = run(command);
    EXPECT_EQ(r.exit_code, 1) << command << '\n' << r.err;
    EXPECT_NE(r.err.find("No such file or directory"), std::string::npos) << command << '\n' << r.err;
  }
  const fs::path program = endless_program();
  const CliRun r = run("run " + program.string() + " -o " + folder + " --max-setpoints 10");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("Is a directory"), std::string::npos) << r.err;
}

}  // namespace
