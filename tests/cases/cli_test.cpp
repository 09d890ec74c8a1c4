// `vepro import` and `vepro plot` end to end: outputs, error messages and exit codes.
#include "tests/support/cli_fixture.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

namespace fs = std::filesystem;

using Result = vepro::testing::CliRun;

class CliTest : public vepro::testing::CliFixture {
 protected:
  CliTest() : CliFixture("vepro_cases_cli_") {}
  Result run(const std::string& args) { return run_binary(VEPRO_EXECUTABLE, args); }
};

TEST_F(CliTest, ImportWritesBaseSetCsv) {
  const fs::path svg = write("square.svg", "<svg><path d=\"M0 0 H10 V10 H0 Z\"/></svg>");
  const Result r = run("import " + svg.string() + " --size 10 --cpm 100 --step 2500 -o " + (dir_ / "out.csv").string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  // Counter-clockwise (machine y up); the start is where Clipper's union puts it.
  EXPECT_EQ(read("out.csv"), "set,x,y\n0,1000,250\n0,1000,500\n0,1000,750\n0,1000,1000\n0,750,1000\n0,500,1000\n"
                             "0,250,1000\n0,0,1000\n0,0,750\n0,0,500\n0,0,250\n0,0,0\n0,250,0\n0,500,0\n0,750,0\n"
                             "0,1000,0\n0,1000,250\n");  // ends with its first point: closed
}

TEST_F(CliTest, ImportIsOneToOneByDefaultAndReportsStrokesAndIgnoredElements) {
  const fs::path svg = write("icon.svg",
                             "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"10mm\" height=\"10mm\" viewBox=\"0 0 10 10\">\n"
                             "<text>label</text>\n<path d=\"M2 5 H8\" fill=\"none\" stroke=\"#000\"/>\n</svg>");
  const Result r = run("import " + svg.string() + " --cpm 100 --step 100 -o " + (dir_ / "out.csv").string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, svg.string() + ":2:1: warning: <text> is ignored: only shapes are imported (convert text to paths)\n" +
                       svg.string() + ":3:1: warning: 1 stroke-only element imported as outlines at their "
                                      "stroke-width, joins and caps (--strokes outline)\n");
  EXPECT_NE(read("out.csv").find("0,800,450\n"), std::string::npos);  // the outline's corner, 1:1 in counts
  const Result centre = run("import " + svg.string() + " --cpm 100 --step 100 --strokes centerline -o " + (dir_ / "c.csv").string());
  EXPECT_EQ(centre.exit_code, 0) << centre.err;
  EXPECT_EQ(read("c.csv").substr(0, 23), "set,x,y\n0,200,500\n0,210");  // open, from the path's start
  EXPECT_EQ(run("import " + svg.string() + " --cpm 100 --step 100 --strokes wide -o x.csv").exit_code, 2);
  EXPECT_EQ(run("import " + svg.string() + " --cpm 100 --step 100 --size 5 --scale 2 -o x.csv").exit_code, 2);
}

TEST_F(CliTest, ImportTakesPocketsDefaultsForCpmAndStep) {
  const fs::path svg = write("square.svg", "<svg width=\"10mm\" height=\"10mm\" viewBox=\"0 0 10 10\"><path d=\"M0 0 H10 V10 H0 Z\"/></svg>");
  const Result defaults = run("import " + svg.string() + " -o " + (dir_ / "defaults.csv").string());
  ASSERT_EQ(defaults.exit_code, 0) << defaults.err;
  const Result given = run("import " + svg.string() + " --cpm 1000 --step 100 -o " + (dir_ / "given.csv").string());
  ASSERT_EQ(given.exit_code, 0) << given.err;
  EXPECT_EQ(read("defaults.csv"), read("given.csv"));
  EXPECT_NE(read("defaults.csv").find("\n0,10000,100\n"), std::string::npos);  // 1000 counts/mm, a sample every 0.1 mm
}

TEST_F(CliTest, ImportErrorNamesFileLineAndColumn) {
  const fs::path svg = write("bad.svg", "<svg>\n<path d=\"M0 0 L1 q\"/>\n</svg>");
  const Result r = run("import " + svg.string() + " --size 10 --cpm 100 --step 100 -o " + (dir_ / "out.csv").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, svg.string() + ":2:18: error: path data: expected a number\n");
  const Result missing = run("import " + (dir_ / "none.svg").string() + " --size 10 --cpm 100 --step 100 -o x.csv");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("cannot open"), std::string::npos);
}

TEST_F(CliTest, PlotWritesThreeViewsAsSvgAndPng) {
  const fs::path stream = write("s.csv", "t,x,y,z,plc,rapid\n0,0,0,5,0,1\n1,0,0,0,0,1\n2,100,0,0,0,0\n3,100,100,0,0,0\n");
  const Result r = run("plot " + stream.string() + " -o " + (dir_ / "p").string() + " --png");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  for (const char* view : {"top", "iso", "front"}) {
    EXPECT_NE(read(std::string("p-") + view + ".svg").find("<svg"), std::string::npos) << view;
    EXPECT_EQ(read(std::string("p-") + view + ".png").substr(1, 3), "PNG") << view;
  }
  // One view into one file, its format by the extension; a pass that does not exist is an error.
  const Result side = run("plot " + stream.string() + " -o " + (dir_ / "side.pdf").string() + " --view side --pass 1 --title t");
  EXPECT_EQ(side.exit_code, 0) << side.err;
  EXPECT_EQ(read("side.pdf").substr(0, 5), "%PDF-");
  const Result pass = run("plot " + stream.string() + " -o " + (dir_ / "x.png").string() + " --pass 2");
  EXPECT_EQ(pass.exit_code, 1);
  EXPECT_EQ(pass.err, "vepro plot: error: " + stream.string() + ": --pass 2: the stream has 1 run (feed moves between rapids)\n");
  const Result ext = run("plot " + stream.string() + " -o " + (dir_ / "x.png").string() + " --stock 1,2,3");
  EXPECT_EQ(ext.exit_code, 2) << ext.err;
  const fs::path bad = write("bad.csv", "t,x,y,z,plc,rapid\n0,0,0,0,0,0\n1,zz,0,0,0,0\n");
  const Result e = run("plot " + bad.string() + " -o " + (dir_ / "q").string());
  EXPECT_EQ(e.exit_code, 1);
  EXPECT_EQ(e.err, "vepro plot: error: " + bad.string() + ":3: column x: 'zz' is not a number\n");
}

TEST_F(CliTest, ViewWritesOneSelfContainedPage) {
  const fs::path stream = write("s.csv", "t,x,y,z,plc,rapid,event\n0,0,0,5000,0,1,\n1,0,0,0,0,0,\n2,100,0,0,0,0,\n3,100,100,0,0,0,\n");
  const fs::path base = write("base.csv", "set,x,y\n0,0,0\n0,100,0\n0,100,100\n");
  const Result r = run("view " + stream.string() + " -o " + (dir_ / "v.html").string() + " --base " + base.string() + " --title T");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const std::string page = read("v.html");
  EXPECT_NE(page.find("\"setpoints\":4"), std::string::npos);
  EXPECT_NE(page.find("{\"imports\": {\"three\": \"data:text/javascript;base64,"), std::string::npos);  // three inside
  EXPECT_EQ(page.find("src=\"http"), std::string::npos);  // nothing fetched at view time
  EXPECT_EQ(page.find("@DATA@"), std::string::npos);
  EXPECT_NE(page.find("\"base\":[\""), std::string::npos);
  const fs::path bad = write("bad.csv", "set,x\n0,0\n");
  const Result e = run("view " + stream.string() + " -o " + (dir_ / "w.html").string() + " --base " + bad.string());
  EXPECT_EQ(e.exit_code, 1);
  EXPECT_EQ(e.err, "vepro view: error: " + bad.string() + ": base.csv:1: expected the header set,x,y or set,x,z\n");
  const fs::path one = write("one.csv", "t,x,y,z,plc,rapid\n0,0,0,0,0,0\n");
  const Result short_stream = run("view " + one.string() + " -o " + (dir_ / "w.html").string());
  EXPECT_EQ(short_stream.exit_code, 1);
  EXPECT_EQ(short_stream.err, "vepro view: error: " + one.string() + ": needs at least two setpoints to show a move\n");
}

TEST_F(CliTest, PlotTablePrintsTheSizeSummary) {
  const fs::path rows = write("rows.csv", "case,base_commands,base_bytes,compressed_bytes,stream_commands,stream_bytes\n"
                                          "Rabbit,220011,1320066,133433,3907907,31263256\n");
  const Result r = run("plot --table " + rows.string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("0.427 %"), std::string::npos);
}

}  // namespace
