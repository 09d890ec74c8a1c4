// `vepro pocket` and `vepro check` as a user runs them: the job folder, exit codes, and the G-code read by rs274.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {

struct Cli : ::testing::Test {
  void SetUp() override {
    dir = fs::path(::testing::TempDir()) / ("vepro-jobs-cli-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  int shell(const std::string& command) {
    const int status = std::system((command + " >" + (dir / "log.txt").string() + " 2>&1").c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string log() {
    std::ifstream in(dir / "log.txt");
    std::ostringstream t;
    t << in.rdbuf();
    return t.str();
  }
  std::string icon(const std::string& name) { return (fs::path(VEPRO_CORPUS_DIR) / "mdi_svg" / "svg" / (name + ".svg")).string(); }
  fs::path dir;
  const std::string vepro = VEPRO_EXECUTABLE;
};

bool on_path(const char* program) { return std::system((std::string("command -v ") + program + " >/dev/null 2>&1").c_str()) == 0; }

}  // namespace

TEST_F(Cli, PocketWritesTheWholeJobFolderAndCheckPassesIt) {
  ASSERT_EQ(shell(vepro + " pocket " + icon("puzzle") + " --size 80 -o " + (dir / "job").string() +
                  " --tool-diameter 3 --depth 2 --step-down 1 --spindle 12000 --tool 2"), 0) << log();
  for (const char* f : {"job.vasm", "layout.vasm", "job.vbin", "job.lst", "base.csv", "stream.csv", "job.ngc", "summary.txt",
                        "job-top.png", "job-iso.svg", "job-front.png", "view.html", "bcur-x.dy10"})
    EXPECT_TRUE(fs::exists(dir / "job" / f)) << f;
  EXPECT_EQ(shell(vepro + " check " + (dir / "job" / "stream.csv").string() + " --stock-top 0 --clearance 2 --safe-z 5 --base " +
                  (dir / "job" / "base.csv").string() + " --tool-diameter 3"), 0) << log();
  EXPECT_NE(log().find("passed"), std::string::npos);
  // The folder reassembles and reruns to the same stream with the documented commands.
  ASSERT_EQ(shell(vepro + " asm " + (dir / "job" / "job.vasm").string() + " -o " + (dir / "again.vbin").string()), 0) << log();
  ASSERT_EQ(shell(vepro + " run " + (dir / "again.vbin").string() + " -o " + (dir / "again.csv").string() + " --kernels 1"), 0) << log();
  EXPECT_EQ(shell("cmp " + (dir / "again.csv").string() + " " + (dir / "job" / "stream.csv").string()), 0);
  // A stream with its rapids made into cuts at depth fails the check, exit 1.
  ASSERT_EQ(shell("(awk -F, 'BEGIN{OFS=\",\"} NR==2{$4=-500} {print}' " + (dir / "job" / "stream.csv").string() + " > " +
                  (dir / "bad.csv").string() + ")"), 0);
  EXPECT_EQ(shell(vepro + " check " + (dir / "bad.csv").string() + " --safe-z 5"), 1);
  EXPECT_NE(log().find("row 1: the stream starts at Z"), std::string::npos) << log();
}

TEST_F(Cli, ClearOutcomesForAToolTooBigAndBadOptions) {
  EXPECT_EQ(shell(vepro + " pocket " + icon("puzzle") + " --size 10 -o " + (dir / "j").string() + " --tool-diameter 20 --depth 1"), 1);
  EXPECT_NE(log().find("nothing to cut"), std::string::npos) << log();
  EXPECT_EQ(shell(vepro + " pocket " + icon("puzzle") + " --size 10 -o " + (dir / "j").string() + " --tool-diameter 1 --depth 1 --stepover 2"), 2);
  EXPECT_NE(log().find("--stepover 2"), std::string::npos) << log();
  EXPECT_EQ(shell(vepro + " pocket " + icon("puzzle") + " --size 10 -o " + (dir / "j").string() + " --tool-diameter 1 --depth 1 --direction up"), 2);
  EXPECT_EQ(shell(vepro + " pocket " + (dir / "missing.svg").string() + " -o " + (dir / "j").string() + " --tool-diameter 1 --depth 1"), 1);
}

// rs274 prints every canonical move: no traverse (G0) may start or end below the clearance plane, and every feed
// move has a feed rate.
TEST_F(Cli, Rs274ReadsThePocketGcodeAndNoTraverseGoesBelowTheClearancePlane) {
  if (!on_path("rs274")) GTEST_SKIP() << "rs274 not found: install linuxcnc-uspace (scripts/setup.sh)";
  ASSERT_EQ(shell(vepro + " pocket " + icon("key") + " --size 60 -o " + (dir / "job").string() +
                  " --tool-diameter 2 --depth 1.5 --step-down 0.75 --spindle 15000 --tool 3 --feed 900 --plunge-feed 250"), 0) << log();
  ASSERT_EQ(shell("rs274 -g " + (dir / "job" / "job.ngc").string() + " " + (dir / "canon.txt").string() + " </dev/null"), 0) << log();
  std::ifstream in(dir / "canon.txt");
  double z = 0;
  size_t traverses = 0, feeds = 0;
  bool spindle = false, tool_change = false, feed_rate = false;
  for (std::string line; std::getline(in, line);) {
    if (line.find("START_SPINDLE_CLOCKWISE") != std::string::npos) spindle = true;
    if (line.find("CHANGE_TOOL") != std::string::npos) tool_change = true;
    if (line.find("SET_FEED_RATE(250") != std::string::npos) feed_rate = true;
    const bool traverse = line.find("STRAIGHT_TRAVERSE(") != std::string::npos;
    if (!traverse && line.find("STRAIGHT_FEED(") == std::string::npos) continue;
    double x = 0, y = 0, nz = 0;
    ASSERT_EQ(std::sscanf(line.c_str() + line.find('(') + 1, "%lf, %lf, %lf", &x, &y, &nz), 3) << line;
    if (traverse) {
      ++traverses;
      if (traverses > 1) ASSERT_GE(z, 2.0 - 1e-9) << line;  // the first traverse starts at rs274's origin
      ASSERT_GE(nz, 2.0 - 1e-9) << line;
    } else {
      ++feeds;
    }
    z = nz;
  }
  EXPECT_GT(traverses, 2u);
  EXPECT_GT(feeds, 100u);
  EXPECT_TRUE(spindle);
  EXPECT_TRUE(tool_change);
  EXPECT_TRUE(feed_rate);
}

// What vepro generates assembles without a warning, and the layout's pointer into the docs names a real section.
TEST_F(Cli, GeneratedProgramsAssembleWithoutWarningsAndPointAtTheirDocs) {
  const fs::path profile = dir / "profile.csv";
  std::ofstream(profile) << "x,z\n0,0\n10,2\n20,0\n";
  ASSERT_EQ(shell(vepro + " pocket " + icon("puzzle") + " --size 30 -o " + (dir / "pocket").string() + " --tool-diameter 3 --depth 1"), 0) << log();
  ASSERT_EQ(shell(vepro + " finish " + profile.string() + " -o " + (dir / "finish").string() +
                  " --tool-diameter 3 --length 10 --stepover 2 --tool-shape flat --tool 4"), 0) << log();
  for (const char* job : {"pocket", "finish"}) {
    ASSERT_EQ(shell(vepro + " asm " + (dir / job / "job.vasm").string() + " -o " + (dir / "again.vbin").string()), 0) << log();
    EXPECT_EQ(log().find("warning"), std::string::npos) << job << ": " << log();
    std::ifstream layout(dir / job / "layout.vasm");
    std::string first;
    std::getline(layout, first);  // ... (docs/jobs.md, "Section").
    const auto open = first.find("(docs/"), comma = first.find(", \"", open), close = first.find("\")", comma);
    ASSERT_TRUE(open != std::string::npos && comma != std::string::npos && close != std::string::npos) << first;
    std::ifstream doc(fs::path(VEPRO_SOURCE_DIR) / first.substr(open + 1, comma - open - 1));
    const std::string section = first.substr(comma + 3, close - comma - 3);
    bool found = false;
    for (std::string line; std::getline(doc, line);)
      found |= line.starts_with("#") && line.find(section) != std::string::npos;
    EXPECT_TRUE(found) << job << ": " << first;
  }
  // finish takes the tool number as pocket does (--tool), the shape as --tool-shape.
  std::ifstream gcode(dir / "finish" / "job.ngc");
  std::ostringstream text;
  text << gcode.rdbuf();
  EXPECT_NE(text.str().find("T4 M6"), std::string::npos);
  EXPECT_EQ(shell(vepro + " finish " + profile.string() + " -o " + (dir / "f2").string() +
                  " --tool-diameter 3 --length 10 --stepover 2 --tool ball"), 2);
}
