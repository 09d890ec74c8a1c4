// Tests of the instruction table and the single-instruction encoding: round trips, rejection, docs/reference/isa.md.
#include "isa/isa.h"
#include "tests/isa/random_instruction.h"

#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

namespace vepro::isa {
namespace {

TEST(IsaTable, ShapesUseKnownLettersAndOptionalOnlyTrailing) {
  std::set<std::string_view> ids;
  for (const Row& r : kRows) {
    EXPECT_TRUE(ids.insert(r.id).second) << r.id;
    EXPECT_LE(r.max_operands(), kMaxOperands) << r.id;
    bool optional_seen = false;
    for (char c : r.shape) {
      EXPECT_NE(allowed_modes(c), 0u) << r.id << " letter " << c;
      const bool optional = c >= 'a' && c <= 'z';
      EXPECT_FALSE(optional_seen && !optional) << r.id << ": required slot after an optional one";
      optional_seen |= optional;
    }
  }
}

TEST(IsaTable, EveryMnemonicResolvesToItsRowsInTableOrder) {
  for (size_t i = 0; i < kRowCount; ++i) {
    auto rows = rows_of(kRows[i].mnemonic);
    EXPECT_NE(std::find(rows.begin(), rows.end(), static_cast<Op>(i)), rows.end()) << kRows[i].id;
    EXPECT_TRUE(std::is_sorted(rows.begin(), rows.end()));
  }
  EXPECT_EQ(rows_of("CLR").size(), rows_of("CLC").size());
  EXPECT_TRUE(rows_of("NOPE").empty());
}

TEST(IsaEncoding, EveryRowRoundTripsThroughEncodeAndDecode) {
  std::mt19937 rng(20261213);
  for (size_t i = 0; i < kRowCount; ++i) {
    for (int trial = 0; trial < 50; ++trial) {
      Instruction in = test::random_instruction(static_cast<Op>(i), rng);
      std::vector<uint32_t> words = encode(in);
      ASSERT_EQ(words.size(), in.size());
      auto back = decode(words, 0);
      ASSERT_TRUE(back) << kRows[i].id << ": " << back.error().reason;
      EXPECT_EQ(*back, in) << format(in);
    }
  }
}

TEST(IsaEncoding, HeaderLayoutMatchesTheDocumentedBits) {
  Instruction in{Op::MOV_RV, 2, {Operand::reg(1), Operand::memory(0x10)}};
  std::vector<uint32_t> words = encode(in);
  ASSERT_EQ(words.size(), 3u);
  EXPECT_EQ(words[0], static_cast<uint32_t>(Op::MOV_RV) << 24 | 2u << 21 | 2u << 18 | 3u << 15);
  EXPECT_EQ(words[1], 1u);
  EXPECT_EQ(words[2], 0x10u);
  Operand c = Operand::curve({1023, 15, 15});
  EXPECT_EQ(c.word, 1023u | 15u << 10 | 16u << 14);
  EXPECT_EQ(c.curve_ref().kernel, 15);
  EXPECT_EQ(Operand::curve({2, 1, -1}).word, 2u | 1u << 10);
}

TEST(IsaDecoding, RejectsMalformedWordsWithAReason) {
  auto header = [](unsigned op, unsigned count, std::initializer_list<unsigned> modes) {
    uint32_t h = op << 24 | count << 21;
    unsigned k = 0;
    for (unsigned m : modes) h |= m << (18 - 3 * k++);
    return h;
  };
  const unsigned mov = static_cast<unsigned>(Op::MOV_RV);
  struct Case {
    std::vector<uint32_t> words;
    std::string reason_part;
  } cases[] = {
      {{0xFF000000u}, "not in the instruction table"},
      {{header(mov, 2, {2, 1}) | 1u, 0, 0}, "reserved header bits"},
      {{header(mov, 1, {2}), 0}, "takes 2 operands"},
      {{header(mov, 2, {2, 1})}, "ends inside"},
      {{header(mov, 2, {2, 7}), 1, 2}, "invalid mode 7"},
      {{header(mov, 2, {1, 1}), 1, 2}, "cannot be an immediate"},
      {{header(mov, 2, {2, 1}), 1024, 2}, "outside 0..1023"},
      {{header(mov, 2, {2, 3}), 1, 6}, "not a multiple of 4"},
      {{header(mov, 2, {2, 1}), 1023, 6}, "status register"},
      {{header(mov, 2, {2, 1, 1}), 1, 6}, "beyond the operand count"},
      {{header(static_cast<unsigned>(Op::QLC_C), 1, {4}), 1u << 20}, "reserved bits"},
      {{header(static_cast<unsigned>(Op::STA_N), 1, {1}), 0x8000}, "mask"},
      {{header(static_cast<unsigned>(Op::END_N), 1, {1}), 16}, "kernel number"},
      {{header(static_cast<unsigned>(Op::MOV_CIN), 3, {4, 1, 1}), 0, 5, 2}, "0 or 1"},
      {{header(static_cast<unsigned>(Op::CMP_RCI), 3, {2, 4, 1}), 1, 0, uint32_t(-1)}, "negative"},
  };
  for (const Case& c : cases) {
    auto r = decode(c.words, 0);
    ASSERT_FALSE(r) << c.reason_part;
    EXPECT_NE(r.error().reason.find(c.reason_part), std::string::npos) << r.error().reason;
    EXPECT_EQ(r.error().word_index, 0u);
  }
  EXPECT_FALSE(decode(std::vector<uint32_t>{}, 0));
}

TEST(IsaFormat, ListingFormUsesSymbolsWhenGiven) {
  Instruction in{Op::MOV_CMII, 4, {Operand::curve({1, 1, -1}), Operand::memory(0x10), Operand::immediate(0), Operand::immediate(199)}};
  EXPECT_EQ(format(in), "MOV C(1.1),@0x10,0,199");
  auto names = [](Mode m, uint32_t w) -> std::optional<std::string_view> {
    if (m == Mode::memory && w == 0x10) return "Rtab";
    return std::nullopt;
  };
  EXPECT_EQ(format(in, names), "MOV C(1.1),Rtab,0,199");
  EXPECT_EQ(format({Op::OUT_C, 1, {Operand::curve({0, 0, 3})}}), "OUT K3.C(0)");
  EXPECT_EQ(format({Op::CLC_F, 1, {Operand::flag(Flag::ZF)}}), "CLC ZF");
  EXPECT_EQ(format({Op::END, 0, {}}), "END");
}

// docs/reference/isa.md must list every table row as `| ID | MNEMONIC | SHAPE | ...` and nothing else.
TEST(IsaDocs, InstructionTableInDocsMatchesTheXMacro) {
  std::ifstream doc(VEPRO_SOURCE_DIR "/docs/reference/isa.md");
  ASSERT_TRUE(doc) << "docs/reference/isa.md is missing";
  std::vector<std::array<std::string, 3>> documented;
  std::string line;
  bool in_table = false;
  while (std::getline(doc, line)) {
    if (line.rfind("<!-- instruction-table -->", 0) == 0) { in_table = true; continue; }
    if (line.rfind("<!-- /instruction-table -->", 0) == 0) in_table = false;
    if (!in_table || line.rfind("| `", 0) != 0) continue;
    std::array<std::string, 3> cells;
    std::stringstream ss(line);
    std::string cell;
    std::getline(ss, cell, '|');
    for (auto& c : cells) {
      std::getline(ss, cell, '|');
      auto first = cell.find('`'), last = cell.rfind('`');
      c = first == std::string::npos || first == last ? "" : cell.substr(first + 1, last - first - 1);
    }
    documented.push_back(cells);
  }
  ASSERT_EQ(documented.size(), kRowCount);
  for (size_t i = 0; i < kRowCount; ++i) {
    EXPECT_EQ(documented[i][0], kRows[i].id) << "row " << i;
    EXPECT_EQ(documented[i][1], kRows[i].mnemonic) << kRows[i].id;
    EXPECT_EQ(documented[i][2], kRows[i].shape.empty() ? "" : std::string(kRows[i].shape)) << kRows[i].id;
  }
}

}  // namespace
}  // namespace vepro::isa
