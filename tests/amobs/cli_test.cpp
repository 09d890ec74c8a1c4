// `vepro offset` end to end: CSV in, CSV/SVG/report out, and file:line errors with exit code 1.
#include "tests/support/cli_fixture.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

using vepro::testing::CliRun;

class OffsetCli : public vepro::testing::CliFixture {
 protected:
  OffsetCli() : CliFixture("amobs_cli_") {}
  CliRun vepro(const std::string& args) { return run_binary(VEPRO_BINARY, "offset " + args); }
};

const char* kPocket =
    "set,x,y\n0,0,0\n0,10000,0\n0,10000,10000\n0,0,10000\n0,0,0\n"
    "1,4000,4000\n1,6000,4000\n1,6000,6000\n1,4000,6000\n1,4000,4000\n";

TEST_F(OffsetCli, WritesCurvesPlotAndReport) {
  const fs::path base = write("base.csv", kPocket);
  const CliRun r = vepro(base.string() + " --radius -500,600 -o " + (dir_ / "off.csv").string() + " --plot " +
                      (dir_ / "off.svg").string() + " --report");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = slurp(dir_ / "off.csv");
  EXPECT_EQ(csv.rfind("radius,curve,x,y\n", 0), 0u);
  // r = -500: inside the boundary and around the island (curves 0 and 1); r = 600: outside, and into the island.
  EXPECT_NE(csv.find("\n-500,0,500.000,500.000\n"), std::string::npos);
  EXPECT_NE(csv.find("\n-500,1,"), std::string::npos);
  EXPECT_EQ(csv.find("\n-500,2,"), std::string::npos);
  EXPECT_NE(csv.find("\n600,1,"), std::string::npos);
  EXPECT_NE(slurp(dir_ / "off.svg").find("<svg"), std::string::npos);
  EXPECT_NE(r.out.find("r=-500 curves=2 closed=2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("e(j): min="), std::string::npos);
}

TEST_F(OffsetCli, ASetIsClosedWhenItsLastPointRepeatsItsFirst) {
  // The same square, once closed by repeating its first point and once left open (three sides), side by side.
  const fs::path base = write("sets.csv",
                              "set,x,y\n0,0,0\n0,10000,0\n0,10000,10000\n0,0,10000\n0,0,0\n"
                              "1,20000,0\n1,30000,0\n1,30000,10000\n1,20000,10000\n");
  const CliRun r = vepro(base.string() + " --radius -1000 --report");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Inside the closed square one closed loop; the open path gives one open curve on its inner side.
  EXPECT_NE(r.err.find("r=-1000 curves=2 closed=1"), std::string::npos) << r.err;
  const CliRun forced = vepro(base.string() + " --radius -1000 --report --closed");
  ASSERT_EQ(forced.exit_code, 0) << forced.err;
  EXPECT_NE(forced.err.find("r=-1000 curves=2 closed=2"), std::string::npos) << forced.err;
}

TEST_F(OffsetCli, ReportsBadCsvWithFileAndLine) {
  const fs::path bad = write("bad.csv", "set,x,y\n0,0,0\n0,1e3,oops\n");
  const CliRun r = vepro(bad.string() + " --radius 5");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("vepro offset: error: " + bad.string() + ":3: y 'oops' is not a finite number"),
            std::string::npos)
      << r.err;
  const CliRun header = vepro(write("h.csv", "x,y\n1,2\n").string() + " --radius 5");
  EXPECT_EQ(header.exit_code, 1);
  EXPECT_NE(header.err.find("h.csv:1: header"), std::string::npos) << header.err;
  const CliRun fields = vepro(write("f.csv", "set,x,y\n0,1\n").string() + " --radius 5");
  EXPECT_EQ(fields.exit_code, 1);
  EXPECT_NE(fields.err.find("f.csv:2: expected 3 fields"), std::string::npos) << fields.err;
  const CliRun missing = vepro((dir_ / "none.csv").string() + " --radius 5");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("none.csv: cannot open"), std::string::npos);
  EXPECT_EQ(vepro(write("ok.csv", kPocket).string()).exit_code, 2);  // --radius is required
}

}  // namespace
