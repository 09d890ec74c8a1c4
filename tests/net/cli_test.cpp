// `vepro serve`, `upload`, `watch`, `status` and `feed` end to end: real processes, the VM as the runner.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>
#include <sys/wait.h>
#include <unistd.h>

namespace vepro::net {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

// A cut along x with SIL interpolation, spindle on and an event, then a move across and a second cut.
constexpr const char* kProgram = R"(        DIM 3
        SIL 5
Px      EQU 0x0
        DATA Px, 0, 10, 40, 25
        ORG 0x100
        SOE
        SLI
        PLC 385895968
        EVE 11
        MOV R(2), 7
        MOV C(2.1), Px, 0, 15
        OUT C(2)
        MOV R(2), -3
        MOV C(3.1), Px, 15, 0
        OUT C(3)
        END
)";

constexpr const char* kFaulty = R"(        DIM 3
        ORG 0x100
Far     EQU 0x40
        MOV R(2), Far
        END
)";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Polls until `ready` or the time is up; processes on a loaded machine start slowly.
template <class Ready>
bool wait_for(Ready ready, std::chrono::seconds limit = 60s) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (!ready()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(20ms);
  }
  return true;
}

// Gone, or a zombie nobody has reaped yet (the server's parent shell exited at once).
bool alive(pid_t pid) {
  if (::kill(pid, 0) != 0) return false;
  const std::string stat = slurp("/proc/" + std::to_string(pid) + "/stat");
  const auto paren = stat.rfind(')');
  return paren == std::string::npos || paren + 2 >= stat.size() || stat[paren + 2] != 'Z';
}

class ServeCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("vepro_net_cli_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (server_pid_ > 0) {
      ::kill(server_pid_, SIGTERM);
      wait_for([&] { return !alive(server_pid_); }, 20s);
    }
    fs::remove_all(dir_);
  }

  int vepro(const std::string& args, const std::string& out_name = "out.txt") {
    const std::string command = std::string(VEPRO_EXECUTABLE) + " " + args + " >" + path(out_name) + " 2>" + path("err.txt");
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // Starts `vepro serve` in the background and returns HOST:PORT once it listens.
  std::string serve(const std::string& args) {
    const std::string command = "sh -c 'echo $$ >" + path("serve.pid") + "; exec " + VEPRO_EXECUTABLE + " serve " + args +
                                " 2>" + path("serve.log") + "' &";
    EXPECT_EQ(std::system(command.c_str()), 0);
    std::smatch m;
    const std::regex listening("listening on port ([0-9]+)");
    std::string log;
    EXPECT_TRUE(wait_for([&] {
      log = slurp(dir_ / "serve.log");
      return std::regex_search(log, m, listening);
    })) << log;
    server_pid_ = std::stoi(slurp(dir_ / "serve.pid"));
    return "127.0.0.1:" + m[1].str();
  }

  // Starts `vepro watch ADDRESS -o CSV` in the background, once it is subscribed to the next run.
  void start_watch(const std::string& address, const std::string& csv) {
    const std::string watch = std::string(VEPRO_EXECUTABLE) + " watch " + address + " -o " + path(csv) + " 2>" +
                              path("watch.err") + "; echo $? >" + path("watch.rc");
    const auto subscriptions = [&] {
      const std::string log = slurp(dir_ / "serve.log");
      const std::regex subscribed("subscribed to the next run");
      return std::distance(std::sregex_iterator(log.begin(), log.end(), subscribed), std::sregex_iterator());
    };
    const auto before = subscriptions();
    ASSERT_EQ(std::system(("sh -c '" + watch + "' &").c_str()), 0);
    ASSERT_TRUE(wait_for([&] { return subscriptions() > before; }));
  }
  // The exit code of the watch, once it has ended.
  std::string watch_rc() {
    EXPECT_TRUE(wait_for([&] { return fs::exists(dir_ / "watch.rc") && !slurp(dir_ / "watch.rc").empty(); }));
    return slurp(dir_ / "watch.rc");
  }

  std::string assemble(const std::string& name, const char* source) {
    std::ofstream(dir_ / (name + ".vasm")) << source;
    EXPECT_EQ(vepro("asm " + path(name + ".vasm") + " -o " + path(name + ".vbin")), 0) << slurp(dir_ / "err.txt");
    return path(name + ".vbin");
  }

  fs::path dir_;
  pid_t server_pid_ = 0;
};

TEST_F(ServeCli, UploadRunWatchWritesTheVmStream) {
  const std::string vbin = assemble("prog", kProgram);
  const std::string address = serve("--listen 127.0.0.1:0 --servo-hz 2000");
  start_watch(address, "watched.csv");
  ASSERT_EQ(vepro("upload " + address + " " + vbin), 0) << slurp(dir_ / "err.txt");
  EXPECT_EQ(slurp(dir_ / "out.txt"), "run 1 started\n");
  EXPECT_EQ(watch_rc(), "0\n") << slurp(dir_ / "watch.err");
  ASSERT_EQ(vepro("run " + vbin + " -o " + path("run.csv")), 0) << slurp(dir_ / "err.txt");
  const std::string csv = slurp(dir_ / "watched.csv");
  EXPECT_EQ(csv, slurp(dir_ / "run.csv"));
  EXPECT_GT(std::count(csv.begin(), csv.end(), '\n'), 5);
  EXPECT_NE(csv.find(",385895968,0,11\n"), std::string::npos) << csv;

  ASSERT_EQ(vepro("status " + address), 0);
  const std::string status = slurp(dir_ / "out.txt");
  EXPECT_NE(status.find("state finished\nrun 1\n"), std::string::npos) << status;
  ASSERT_EQ(vepro("feed " + address + " -0.25"), 0) << slurp(dir_ / "err.txt");
  EXPECT_EQ(slurp(dir_ / "out.txt"), "feed -0.250\n");
  ASSERT_EQ(vepro("status " + address), 0);
  EXPECT_NE(slurp(dir_ / "out.txt").find("feed -0.250\n"), std::string::npos);
}

// The feed override goes through the same interpolator as `vepro run --feed`: at a constant feed the files agree.
TEST_F(ServeCli, AtAConstantFeedTheWatchedStreamIsVeproRunFeed) {
  const std::string vbin = assemble("prog", kProgram);
  const std::string address = serve("--listen 127.0.0.1:0 --servo-hz 0");
  for (const std::string feed : {"0.37", "0.05"}) {
    ASSERT_EQ(vepro("feed " + address + " " + feed), 0) << slurp(dir_ / "err.txt");
    EXPECT_EQ(slurp(dir_ / "out.txt"), "feed " + feed + "0\n");
    fs::remove(dir_ / "watch.rc");
    start_watch(address, "watched.csv");
    ASSERT_EQ(vepro("upload " + address + " " + vbin), 0) << slurp(dir_ / "err.txt");
    EXPECT_EQ(watch_rc(), "0\n") << slurp(dir_ / "watch.err");
    ASSERT_EQ(vepro("run " + vbin + " --feed " + feed + " -o " + path("run.csv")), 0) << slurp(dir_ / "err.txt");
    const std::string csv = slurp(dir_ / "watched.csv");
    EXPECT_EQ(csv, slurp(dir_ / "run.csv")) << "feed " << feed;
    EXPECT_GT(std::count(csv.begin(), csv.end(), '\n'), 50);
  }
}

TEST_F(ServeCli, StopEndsTheRunTheWatcherFollows) {
  const std::string vbin = assemble("prog", kProgram);
  const std::string address = serve("--listen 127.0.0.1:0 --servo-hz 2000");
  EXPECT_EQ(vepro("stop " + address), 1);
  EXPECT_EQ(slurp(dir_ / "err.txt"), "vepro stop: error: " + address + ": bad request: no run is in progress\n");
  ASSERT_EQ(vepro("feed " + address + " 0"), 0) << slurp(dir_ / "err.txt");  // held: it would never end
  start_watch(address, "watched.csv");
  ASSERT_EQ(vepro("upload " + address + " " + vbin), 0) << slurp(dir_ / "err.txt");
  ASSERT_EQ(vepro("stop " + address), 0) << slurp(dir_ / "err.txt");
  EXPECT_EQ(watch_rc(), "3\n");
  EXPECT_NE(slurp(dir_ / "watch.err").find("run 1 stopped: by client 127.0.0.1:"), std::string::npos)
      << slurp(dir_ / "watch.err");
  ASSERT_EQ(vepro("status " + address), 0);
  EXPECT_NE(slurp(dir_ / "out.txt").find("state stopped\nrun 1\n"), std::string::npos) << slurp(dir_ / "out.txt");
}

TEST_F(ServeCli, ErrorsNameTheFileOrServer) {
  const std::string faulty = assemble("faulty", kFaulty);
  const std::string address = serve("--listen 127.0.0.1:0 --token s3cret");
  EXPECT_EQ(vepro("upload " + address + " " + faulty + " --token s3cret"), 3);
  EXPECT_NE(slurp(dir_ / "err.txt").find("vepro upload: error: " + faulty + ": run failed: "), std::string::npos)
      << slurp(dir_ / "err.txt");
  EXPECT_NE(slurp(dir_ / "err.txt").find("memory address 64 holds no data"), std::string::npos);

  std::ofstream(dir_ / "junk.vbin") << "not an object file";
  EXPECT_EQ(vepro("upload " + address + " " + path("junk.vbin") + " --token s3cret"), 1);
  EXPECT_NE(slurp(dir_ / "err.txt").find("vepro upload: error: " + path("junk.vbin") + ": image rejected: byte "),
            std::string::npos)
      << slurp(dir_ / "err.txt");

  EXPECT_EQ(vepro("status " + address + " --token wrong"), 1);
  EXPECT_EQ(slurp(dir_ / "err.txt"), "vepro status: error: " + address + ": unauthorized: wrong token\n");
  EXPECT_EQ(vepro("feed " + address + " 0.0005 --token s3cret"), 2);
  EXPECT_EQ(vepro("serve --listen 0.0.0.0:0"), 2);
  EXPECT_NE(slurp(dir_ / "err.txt").find("needs --token"), std::string::npos);
}

}  // namespace
}  // namespace vepro::net
