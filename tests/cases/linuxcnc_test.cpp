// The batch driver end to end on the finishing cases, and a real consumer of its streams: LinuxCNC's rs274
// interpreter reading the `vepro gcode` export.
#include "tests/support/gcode_path.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

struct Setpoint {
  long long x = 0, y = 0, z = 0;
  bool rapid = false;
};

bool on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');)
    if (!dir.empty() && ::access((fs::path(dir) / program).c_str(), X_OK) == 0) return true;
  return false;
}

// Rows of a `vepro run` CSV (t,x,y,z,plc,rapid,event).
std::vector<Setpoint> read_stream(const fs::path& csv) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t,x,y,z,plc,rapid,event");
  std::vector<Setpoint> rows;
  while (std::getline(in, line)) {
    Setpoint p;
    long long t = 0, plc = 0, rapid = 0;
    EXPECT_EQ(std::sscanf(line.c_str(), "%lld,%lld,%lld,%lld,%lld,%lld", &t, &p.x, &p.y, &p.z, &plc, &rapid), 6) << line;
    p.rapid = rapid == 1;
    rows.push_back(p);
  }
  return rows;
}

class LinuxCncTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("vepro_linuxcnc_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs a shell command with its output in dir_/log.txt; returns the exit status.
  int shell(const std::string& command) {
    const int status = std::system((command + " >" + (dir_ / "log.txt").string() + " 2>&1").c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string log() {
    std::ifstream in(dir_ / "log.txt");
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
  }
  // The batch driver on one case: out/<name>/stream.csv, plots, out/sizes.csv.
  void run_case(const std::string& name) {
    ASSERT_EQ(shell(std::string(VEPRO_SOURCE_DIR) + "/examples/cases/run-all.sh --vepro " + VEPRO_EXECUTABLE +
                    " --out " + (dir_ / "out").string() + " " + name),
              0)
        << log();
  }
  fs::path dir_;
};

TEST_F(LinuxCncTest, BatchRunsTheSphereAsZigZagPassesOnTheHemisphere) {
  run_case("sphere");
  const fs::path out = dir_ / "out";
  for (const char* view : {"top", "iso", "front"})
    for (const char* ext : {".svg", ".png"}) EXPECT_TRUE(fs::exists(out / "sphere" / (std::string("sphere-") + view + ext)));
  const auto rows = read_stream(out / "sphere" / "stream.csv");
  ASSERT_GT(rows.size(), 100000u);
  // Cutting moves lie on the sphere of radius 50 mm about (50, 50, 0) mm, or on the base plane Z = 0 where the
  // zig-zag steps to the next pass at depth (SLK), up to the end of the last pass (the return to the start
  // follows it).
  std::size_t last_pass_end = 0;
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (rows[i].z == 0) last_pass_end = i;
  std::map<long long, std::size_t> pass_start;  // y of each pass -> its first setpoint on the sphere
  for (std::size_t i = 1; i <= last_pass_end; ++i) {
    // Not the vertical feed moves between the clearance plane and a pass (entries and retracts).
    if (rows[i].rapid || rows[i].z == 0 || (rows[i].x == rows[i - 1].x && rows[i].y == rows[i - 1].y)) continue;
    const double dx = rows[i].x - 50000.0, dy = rows[i].y - 50000.0, dz = static_cast<double>(rows[i].z);
    // Within 3 counts: base points and offset results are each rounded to counts, plus chord sag.
    ASSERT_NEAR(std::sqrt(dx * dx + dy * dy + dz * dz), 50000, 3) << "setpoint " << i;
    pass_start.emplace(rows[i].y, i);
  }
  ASSERT_EQ(pass_start.size(), 100u);
  // Zig-zag: each pass starts on the side where the one before ended (x < 50 mm after odd passes).
  std::size_t pass = 0;
  for (const auto& [y, i] : pass_start) EXPECT_EQ(rows[i].x > 50000, pass++ % 2 == 0) << "pass at y " << y;
  // The size table row: the image is smaller than zstd -19 of the raw stream.
  std::ifstream sizes(out / "sizes.csv");
  std::string header, row;
  std::getline(sizes, header);
  std::getline(sizes, row);
  EXPECT_EQ(header, "case,base_commands,base_bytes,compressed_bytes,stream_commands,stream_bytes,image_bytes,zstd_bytes");
  unsigned long long base = 0, base_bytes = 0, compressed = 0, stream = 0, stream_bytes = 0, image = 0, zstd = 0;
  ASSERT_EQ(std::sscanf(row.c_str(), "sphere,%llu,%llu,%llu,%llu,%llu,%llu,%llu", &base, &base_bytes, &compressed, &stream,
                        &stream_bytes, &image, &zstd),
            7)
      << row;
  EXPECT_EQ(base, 1000u);
  EXPECT_EQ(stream, rows.size());
  EXPECT_EQ(stream_bytes, 12 * rows.size());
  EXPECT_LT(image, zstd);
}

// rs274 interprets the export and every setpoint lies within the G-code tolerance of the interpreted path (plus
// rs274's printed 0.1 um); the export is far shorter than the stream.
TEST_F(LinuxCncTest, Rs274ReadsTheGcodeExportAndEverySetpointLiesOnItsPath) {
  if (!on_path("rs274")) GTEST_SKIP() << "rs274 not found: install linuxcnc-uspace (scripts/setup.sh)";
  run_case("handset");
  const fs::path stream = dir_ / "out" / "handset" / "stream.csv", ngc = dir_ / "handset.ngc", canon = dir_ / "canon.txt";
  for (const double tolerance : {0.005, 0.02}) {
    ASSERT_EQ(shell(std::string(VEPRO_EXECUTABLE) + " gcode " + stream.string() + " -o " + ngc.string() + " --gcode-tolerance " +
                    std::to_string(tolerance)),
              0)
        << log();
    ASSERT_EQ(shell("rs274 -g " + ngc.string() + " " + canon.string() + " </dev/null"), 0) << log();
    std::size_t traverses = 0;
    const std::vector<vepro::test::PathMove> path = vepro::test::read_canon(canon.string(), 1000, &traverses);
    std::vector<std::array<double, 3>> points;
    for (const Setpoint& p : read_stream(stream)) points.push_back({double(p.x), double(p.y), double(p.z)});
    EXPECT_LE(vepro::test::largest_deviation(points, path), tolerance * 1000 + 0.2);
    EXPECT_LT(path.size() * 5, points.size()) << "moves of " << points.size() << " setpoints";
    EXPECT_GT(traverses, 1u);  // (the Handset's passes lie in XZ planes: lines only; tests/jobs/cli_test.cpp has a pocket's arcs)
  }
}

}  // namespace
