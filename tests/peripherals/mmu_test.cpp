// Register file and memory image: every access bounds-checked, snapshots share curves until written.
#include "peripherals/mmu.h"

#include <gtest/gtest.h>

#include "peripherals/fault.h"

using namespace vepro::periph;

namespace {
std::string fault_text(auto&& f, FaultKind expected) {
  try {
    f();
  } catch (const FaultError& e) {
    EXPECT_EQ(e.kind(), expected) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no fault";
  return {};
}
}  // namespace

TEST(RegisterFile, ScalarBoundsAndStatus) {
  RegisterFile r(3);
  r.set_r(1022, -5);
  EXPECT_EQ(r.r(1022), -5);
  EXPECT_NE(fault_text([&] { r.r(1024); }, FaultKind::kRegister).find("R(1024)"), std::string::npos);
  EXPECT_NE(fault_text([&] { r.set_r(1023, 1); }, FaultKind::kRegister).find("read-only"), std::string::npos);
  r.set_flag(Flag::OE, true);
  r.set_compare(-3);
  EXPECT_TRUE(r.flag(Flag::LT));
  EXPECT_FALSE(r.flag(Flag::ZF));
  EXPECT_TRUE(r.flag(Flag::OE));
  EXPECT_EQ(r.r(1023), (1 << 1) | (1 << 7));  // LT = bit 1, OE = bit 7
  r.set_compare(0);
  EXPECT_TRUE(r.flag(Flag::ZF));
  EXPECT_FALSE(r.flag(Flag::LT));
}

TEST(RegisterFile, CurveIndexIsCheckedAgainstNcr) {
  RegisterFile r(3);
  EXPECT_NE(fault_text([&] { r.c(3); }, FaultKind::kRegister).find("C(3) is outside C(0)..C(2)"), std::string::npos);
  EXPECT_THROW(RegisterFile(0), FaultError);
}

TEST(RegisterFile, ShareIsCopyOnWrite) {
  RegisterFile master(3);
  master.set_r(4, 10);
  master.edit_c(2).set_axis(1, {1, 2});
  RegisterFile copy = master.share();
  copy.set_r(4, 11);
  copy.edit_c(2).axis_mut(1)[0] = 5;
  EXPECT_EQ(master.r(4), 10);
  EXPECT_EQ(master.c(2).at(1, 0), 1);
  EXPECT_EQ(copy.c(2).at(1, 0), 5);
  EXPECT_EQ(copy.position(3)[2], 0);
  copy.position(3)[0] = 42;
  EXPECT_EQ(copy.r(1), 42);
}

TEST(MemoryImage, WordsInsideOneSegmentOnly) {
  MemoryImage m({{16, {1, 2, 3}}, {0, {7}}});
  EXPECT_EQ(m.word(0), 7u);
  EXPECT_EQ(m.word(24), 3u);
  auto w = m.words(20, 27);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0], 2u);
  EXPECT_EQ(m.words_from(20).size(), 2u);
  fault_text([&] { m.word(4); }, FaultKind::kMemory);
  fault_text([&] { m.word(2); }, FaultKind::kMemory);
  fault_text([&] { m.word(28); }, FaultKind::kMemory);
  EXPECT_NE(fault_text([&] { m.words(16, 30); }, FaultKind::kMemory).find("whole words"), std::string::npos);
  EXPECT_NE(fault_text([&] { m.words(0, 19); }, FaultKind::kMemory).find("one data segment"), std::string::npos);
  fault_text([&] { m.words(20, 15); }, FaultKind::kMemory);
  EXPECT_THROW(MemoryImage({{0, {1, 2}}, {4, {3}}}), std::invalid_argument);
}
