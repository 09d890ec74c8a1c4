// Tests of the .vbin reader/writer: round trip, and every damaged or inconsistent file is refused with a located reason.
#include "object/vbin.h"
#include "isa/isa.h"

#include <gtest/gtest.h>

#include <random>

namespace vepro::object {
namespace {

using isa::Operand;

Program sample_program() {
  Program p;
  p.config = {3, 0, 0, 3, 1, 4, 6};
  p.code_origin = 0x2018;
  p.entry = 0x2018;
  isa::encode({isa::Op::SLI, 0, {}}, p.code);
  isa::encode({isa::Op::MOV_RV, 2, {Operand::reg(1), Operand::memory(0x0)}}, p.code);
  isa::encode({isa::Op::BNE_L, 1, {Operand::code(0x201C)}}, p.code);
  isa::encode({isa::Op::END, 0, {}}, p.code);
  isa::encode({isa::Op::OUT_C, 1, {Operand::curve({0, 0, -1})}}, p.code);
  isa::encode({isa::Op::END_N, 1, {Operand::immediate(1)}}, p.code);
  p.memory = {{0x0, {1, 2, 3}}, {0x10, {7}}};
  p.blocks = {{1, 0x2018 + 4 * 7}};
  p.symbols = {{"Loop", SymbolKind::label, 0x201C}, {"X", SymbolKind::def, 1}, {"X0", SymbolKind::equ, 0}};
  p.files = {"main.vasm"};
  p.lines = {{0x2018, 0, 3, 9}, {0x201C, 0, 4, 9}};
  return p;
}

std::span<const std::byte> view(const std::vector<std::byte>& b) { return b; }

TEST(Vbin, WriteThenReadGivesTheSameProgram) {
  const Program p = sample_program();
  auto bytes = write(p);
  auto back = read(bytes);
  ASSERT_TRUE(back) << back.error().message();
  EXPECT_EQ(*back, p);
  EXPECT_EQ(write(*back), bytes);
}

TEST(Vbin, HeaderStartsWithMagicAndLittleEndianProbe) {
  auto bytes = write(sample_program());
  ASSERT_GE(bytes.size(), 20u);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(bytes.data()), 4), "VBIN");
  EXPECT_EQ(std::to_integer<int>(bytes[12]), 0x04);
  EXPECT_EQ(std::to_integer<int>(bytes[15]), 0x01);
}

TEST(Vbin, OtherFormatVersionsAreRefused) {
  auto bytes = write(sample_program());
  bytes[4] = std::byte{1};  // version 1 had no SFZ in CONF
  uint32_t crc = crc32(view(bytes).first(bytes.size() - 4));
  for (int k = 0; k < 4; ++k) bytes[bytes.size() - 4 + k] = std::byte{static_cast<unsigned char>(crc >> (8 * k))};
  auto r = read(bytes);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().offset, 4u);
  EXPECT_NE(r.error().reason.find("format version 1, this reader knows version 4"), std::string::npos) << r.error().message();
}

TEST(Vbin, EveryTruncationIsRefused) {
  auto bytes = write(sample_program());
  for (size_t n = 0; n < bytes.size(); ++n) {
    auto r = read(view(bytes).first(n));
    ASSERT_FALSE(r) << "accepted " << n << " of " << bytes.size() << " bytes";
    EXPECT_LE(r.error().offset, n);
    EXPECT_FALSE(r.error().reason.empty());
  }
}

TEST(Vbin, EveryFlippedBitIsRefused) {
  auto bytes = write(sample_program());
  for (size_t i = 0; i < bytes.size() * 8; ++i) {
    auto damaged = bytes;
    damaged[i / 8] ^= std::byte{static_cast<unsigned char>(1u << (i % 8))};
    auto r = read(damaged);
    ASSERT_FALSE(r) << "accepted a flip of bit " << i;
  }
}

// Inconsistent content with a correct checksum: the reader's semantic checks must catch it.
TEST(Vbin, InconsistentProgramsAreRefusedWithTheReason) {
  struct Case {
    const char* reason_part;
    void (*damage)(Program&);
  } cases[] = {
      {"DIM", [](Program& p) { p.config.dim = 0; }},
      {"WOR", [](Program& p) { p.config.wor = 2; }},
      {"SFZ 1023 is outside 0..1022", [](Program& p) { p.config.sfz = 1023; }},
      {"no code", [](Program& p) { p.code.clear(); }},
      {"code address 0x201C", [](Program& p) { p.code[1] = 0xFF000000u; }},
      {"entry address", [](Program& p) { p.entry = 0x201C + 4; }},
      {"overlaps the code", [](Program& p) { p.memory.push_back({0x2020, {1}}); }},
      {"touches", [](Program& p) { p.memory[1].address = 0xC; }},
      {"is empty", [](Program& p) { p.memory[1].words.clear(); }},
      {"kernel 16", [](Program& p) { p.blocks[0].kernel = 16; }},
      {"not an instruction", [](Program& p) { p.blocks[0].address = 0x2020; }},
      {"out of order", [](Program& p) { std::swap(p.symbols[0], p.symbols[1]); }},
      {"register 1024", [](Program& p) { p.symbols[1].value = 1024; }},
      {"not an identifier", [](Program& p) { p.symbols[1].name = "1x"; }},
      {"names file 1", [](Program& p) { p.lines[0].file = 1; }},
      {"1-based", [](Program& p) { p.lines[0].line = 0; }},
  };
  for (const Case& c : cases) {
    Program p = sample_program();
    c.damage(p);
    auto r = read(write(p));
    ASSERT_FALSE(r) << c.reason_part;
    EXPECT_NE(r.error().reason.find(c.reason_part), std::string::npos) << r.error().message();
  }
}

TEST(Vbin, RandomGarbageNeverCrashes) {
  std::mt19937 rng(7);
  auto good = write(sample_program());
  for (int trial = 0; trial < 2000; ++trial) {
    auto bytes = good;
    int edits = 1 + trial % 8;
    for (int e = 0; e < edits; ++e) bytes[rng() % bytes.size()] = std::byte{static_cast<unsigned char>(rng())};
    // Fix the checksum so the edits reach the field checks.
    uint32_t crc = crc32(view(bytes).first(bytes.size() - 4));
    for (int k = 0; k < 4; ++k) bytes[bytes.size() - 4 + k] = std::byte{static_cast<unsigned char>(crc >> (8 * k))};
    auto r = read(bytes);
    if (r) {
      EXPECT_EQ(write(*r), bytes);  // whatever is accepted is consistent enough to write back identically
    }
  }
}

TEST(Crc32, MatchesTheStandardCheckValue) {
  const char* text = "123456789";
  EXPECT_EQ(crc32(std::as_bytes(std::span(text, 9))), 0xCBF43926u);
}

}  // namespace
}  // namespace vepro::object
