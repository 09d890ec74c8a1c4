// The thesis programs run to completion on small data; Table 5-5's four-kernel rewrite and its two-kernel
// cut give exactly the setpoints of Table 5-3, threaded or not.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "dy10/container.h"
#include "peripherals/feed.h"
#include "thesis_data.h"
#include "vm_test_util.h"

using namespace vepro;
using namespace vepro::vm::testing;

namespace {

object::Program thesis(const std::string& name, OffsetTable table = OffsetTable::kSawtooth) {
  auto r = assembler::assemble_file(std::string(VEPRO_EXAMPLES) + "/thesis/" + name);
  EXPECT_TRUE(r.ok()) << name << " does not assemble";
  object::Program p = with_thesis_memory(*r.program, 50, kThesisPoints, table);
  p.config.sil = 40;  // coarser interpolation than the default 1 count keeps the streams (and the test) small
  return p;
}

// No safe-Z option: the programs declare SFZ Zup.
vm::MachineOptions options(bool threaded) {
  vm::MachineOptions o;
  o.threaded = threaded;
  return o;
}

}  // namespace

// The listings carry their data (examples/thesis/table5-3-data.vasm): the image thesis_memory() describes.
TEST(Thesis, ListingsShipTheDocumentedData) {
  for (const char* name : {"table5-3.vasm", "table5-5.vasm", "table5-5-two-kernels.vasm"}) {
    auto r = assembler::assemble_file(std::string(VEPRO_EXAMPLES) + "/thesis/" + name);
    ASSERT_TRUE(r.ok()) << name << " does not assemble";
    ASSERT_EQ(r.program->memory.size(), 1u) << name;
    const object::Segment expected = thesis_memory();
    EXPECT_EQ(r.program->memory[0].address, expected.address) << name;
    EXPECT_EQ(r.program->memory[0].words, expected.words) << name;
    EXPECT_EQ(r.program->config.sil, 40u) << name;
  }
}

TEST(Thesis, Table53RunsAndCutsOneCurvePerY) {
  VmRun run = run_program(thesis("table5-3.vasm"), options(false));
  ASSERT_FALSE(run.result.fault) << run.fault_text();
  const auto& s = run.stream();
  ASSERT_GT(s.size(), 100000u);
  EXPECT_EQ(std::vector<int32_t>(s.row(0).begin(), s.row(0).end()), (std::vector<int32_t>{1000, 0, 30000}));
  EXPECT_EQ(std::vector<int32_t>(s.row(s.size() - 1).begin(), s.row(s.size() - 1).end()),
            (std::vector<int32_t>{1000, 0, 30000}));
  std::set<int32_t> cut_y;
  size_t rapid = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s.rapid(i)) {
      ++rapid;
    } else if (i > 0 && !s.rapid(i - 1) && s.row(i)[1] == s.row(i - 1)[1]) {
      cut_y.insert(s.row(i)[1]);
    }
    for (int k = 0; i > 0 && k < 3; ++k) ASSERT_LE(std::abs(s.row(i)[k] - s.row(i - 1)[k]), 40) << "SIL at setpoint " << i;
  }
  EXPECT_EQ(cut_y.size(), 100u);  // 100 passes at Y = 0, 1000, ..., 99000
  EXPECT_EQ(*cut_y.begin(), 0);
  EXPECT_EQ(*cut_y.rbegin(), 99000);
  EXPECT_GT(rapid, 100u);
  bool at_zup = false;  // MOV Zup,5: the rapid moves between passes rise to Z = 5 (SFZ Zup)
  for (size_t i = 0; i < s.size() && !at_zup; ++i) at_zup = s.rapid(i) && s.row(i)[2] == 5;
  EXPECT_TRUE(at_zup);
}

// The same over a base curve of 4000 points (the benchmark's rewrite of the listings): the streams agree.
TEST(Thesis, Table55GivesTheSetpointsOfTable53OnADenseCurve) {
  auto dense = [](const char* name) {
    std::ifstream in(std::string(VEPRO_EXAMPLES) + "/thesis/" + name);
    std::stringstream text;
    text << in.rdbuf();
    object::Program p = with_thesis_memory(assemble_or_fail(resized_thesis_source(text.str(), 4000), name), 50, 4000);
    EXPECT_EQ(p.code_origin, 0x1A0u + 8 * 4000) << name << ": the code follows the dense data";
    p.config.sil = 4000;
    return p;
  };
  VmRun sequential = run_program(dense("table5-3.vasm"), options(false));
  ASSERT_FALSE(sequential.result.fault) << sequential.fault_text();
  // The dense curve is used: its stream is not the 1000-point listing's.
  VmRun sparse = run_program(thesis("table5-3.vasm"), options(false));
  ASSERT_FALSE(sparse.result.fault) << sparse.fault_text();
  ASSERT_NE(sequential.stream(), sparse.stream());
  ASSERT_GT(sequential.stream().size(), 100u * 2);
  VmRun parallel = run_program(dense("table5-5.vasm"), options(true));
  ASSERT_FALSE(parallel.result.fault) << parallel.fault_text();
  EXPECT_EQ(parallel.stream(), sequential.stream());
}

TEST(Thesis, Table55GivesTheSetpointsOfTable53) {
  VmRun sequential = run_program(thesis("table5-3.vasm"), options(false));
  ASSERT_FALSE(sequential.result.fault) << sequential.fault_text();
  std::vector<std::vector<uint64_t>> counts;
  for (bool threaded : {false, true}) {
    VmRun parallel = run_program(thesis("table5-5.vasm"), options(threaded));
    ASSERT_FALSE(parallel.result.fault) << parallel.fault_text();
    EXPECT_EQ(parallel.stream(), sequential.stream()) << (threaded ? "threaded" : "single-threaded");
    counts.push_back(parallel.result.instructions);
    for (int k = 1; k <= 4; ++k) EXPECT_GT(parallel.result.instructions[k], 20u * 6) << "kernel " << k << ": 20 rounds";
  }
  EXPECT_EQ(counts[0], counts[1]);
}

// The benchmark's parallel program for two cores: the master offsets the even passes, kernel 1 the odd ones.
TEST(Thesis, TwoKernelCutGivesTheSetpointsOfTable53) {
  for (OffsetTable table : {OffsetTable::kSawtooth, OffsetTable::kRamp}) {
    VmRun sequential = run_program(thesis("table5-3.vasm", table), options(false));
    ASSERT_FALSE(sequential.result.fault) << sequential.fault_text();
    for (bool threaded : {false, true}) {
      VmRun parallel = run_program(thesis("table5-5-two-kernels.vasm", table), options(threaded));
      ASSERT_FALSE(parallel.result.fault) << parallel.fault_text();
      EXPECT_EQ(parallel.stream(), sequential.stream()) << (threaded ? "threaded" : "single-threaded");
      EXPECT_GT(parallel.result.instructions[1], 50u * 5) << "kernel 1: 50 rounds";
      for (size_t k = 2; k < parallel.result.instructions.size(); ++k) EXPECT_EQ(parallel.result.instructions[k], 0u);
    }
  }
}

// Table 5-9 with its data: the base curve's CSV is what `vepro dy10 decode` makes of table5-9-curve.dy10 (the
// README's first command), supplied here through the assembler's file hook.
TEST(Thesis, Table59PocketsTheRectangleAtTwoLevels) {
  const std::string dir = std::string(VEPRO_EXAMPLES) + "/thesis/";
  auto axes = dy10::read_container(dy10::read_word_file(dir + "table5-9-curve.dy10"));
  ASSERT_EQ(axes.size(), 2u);
  std::string csv = axes[0].name + "," + axes[1].name + "\n";
  for (size_t k = 0; k < axes[0].samples.size(); ++k)
    csv += std::to_string(axes[0].samples[k]) + "," + std::to_string(axes[1].samples[k]) + "\n";
  assembler::Options asm_options;
  asm_options.read_file = [&](const std::string& path) -> std::optional<std::string> {
    if (path.ends_with("/table5-9-curve.csv")) return csv;
    return assembler::read_whole_file(path);
  };
  auto r = assembler::assemble_file(dir + "table5-9.vasm", asm_options);
  ASSERT_TRUE(r.ok());
  VmRun run = run_program(*r.program, options(false));
  ASSERT_FALSE(run.result.fault) << run.fault_text();
  const auto& s = run.stream();
  EXPECT_EQ(s.size(), 801129u);  // the figure in examples/thesis/README.md
  // Cutting moves of the two passes at each level: inside the 55 mm rectangle from (10, 10) mm by 3 and 6 mm.
  std::map<int32_t, std::array<int32_t, 4>> box;  // z -> min x, max x, min y, max y
  for (size_t i = 1; i < s.size(); ++i) {
    if (s.rapid(i)) continue;
    auto p = s.row(i);
    auto [it, fresh] = box.try_emplace(p[2], std::array<int32_t, 4>{p[0], p[0], p[1], p[1]});
    auto& b = it->second;
    b = {std::min(b[0], p[0]), std::max(b[1], p[0]), std::min(b[2], p[1]), std::max(b[3], p[1])};
  }
  ASSERT_TRUE(box.count(-1000) && box.count(-2000));
  EXPECT_EQ(box[-1000], (std::array<int32_t, 4>{13000, 62000, 13000, 62011}));
  EXPECT_EQ(box[-2000], (std::array<int32_t, 4>{13000, 62000, 13000, 62011}));
  EXPECT_EQ(std::vector<int32_t>(s.row(s.size() - 1).begin(), s.row(s.size() - 1).end()),
            (std::vector<int32_t>{0, 0, 30000}));
}

TEST(Examples, SmallVmProgramsRunTheSameThreadedAndNot) {
  for (const char* name : {"circle.vasm", "parallel.vasm"}) {
    auto r = assembler::assemble_file(std::string(VEPRO_EXAMPLES) + "/vm/" + name);
    ASSERT_TRUE(r.ok()) << name << " does not assemble";
    VmRun serial = run_program(*r.program, options(false));
    VmRun threaded = run_program(*r.program, options(true));
    ASSERT_FALSE(serial.result.fault) << name << ": " << serial.fault_text();
    EXPECT_GT(serial.stream().size(), 1000u) << name;
    EXPECT_EQ(serial.stream(), threaded.stream()) << name;
  }
}

// docs/reference/isa.md, "Feedrate": at -1000 the axes and events are the stream reversed, while the PLC word and the rapid
// flag of each row after the first are those of the move it retraces, i.e. of the next setpoint forward.
TEST(Examples, FullFeedBackwardsReversesTheStreamWithTheRetracedMovesFlags) {
  for (const char* name : {"vm/circle.vasm", "thesis/table5-5.vasm"}) {
    auto r = assembler::assemble_file(std::string(VEPRO_EXAMPLES) + "/" + name);
    ASSERT_TRUE(r.ok()) << name;
    VmRun run = run_program(*r.program, options(true));
    ASSERT_FALSE(run.result.fault) << name << ": " << run.fault_text();
    const periph::SetpointBlock& s = run.stream();
    const periph::SetpointBlock back = periph::resample(s, -periph::kFeedMax);
    const size_t n = s.size();
    ASSERT_EQ(back.size(), n) << name;
    size_t plain_differs = 0;
    for (size_t k = 0; k < n; ++k) {
      const size_t same = n - 1 - k, retraced = k == 0 ? n - 1 : n - k;
      ASSERT_TRUE(std::equal(back.row(k).begin(), back.row(k).end(), s.row(same).begin())) << name << " row " << k;
      ASSERT_EQ(back.flags[k] & periph::kEvent, s.flags[same] & periph::kEvent) << name << " row " << k;
      ASSERT_EQ(back.event[k], s.event[same]) << name << " row " << k;
      ASSERT_EQ(back.plc[k], s.plc[retraced]) << name << " row " << k;
      ASSERT_EQ(back.rapid(k), s.rapid(retraced)) << name << " row " << k;
      plain_differs += back.plc[k] != s.plc[same] || back.rapid(k) != s.rapid(same);
    }
    EXPECT_GT(plain_differs, 0u) << name << ": the stream has no PLC or rapid change to show the shift";
  }
}
