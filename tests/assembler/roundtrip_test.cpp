// Round trips: every table row (encode → format → assemble), call form = listing form, and
// disassemble → assemble byte-identity for the thesis examples and for seeded random programs.
#include "assembler/assembler.h"
#include "thesis_files.h"
#include "assembler/disassembler.h"
#include "object/vbin.h"
#include "tests/isa/random_instruction.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace vepro::assembler {
namespace {

// Declarations under which every operand the random generator makes is in range.
const std::string kWideOpen = "        DIM 15\n        NCR 1024\n";

Result must_assemble(const std::string& source, const std::string& name = "test.vasm") {
  Result r = assemble(source, name);
  std::string messages;
  for (const Diagnostic& d : r.diagnostics)
    if (d.severity == Diagnostic::Severity::error) messages += format(d);
  EXPECT_TRUE(r.ok()) << messages << "---\n" << source;
  return r;
}

// Blocks for every kernel, so that any STA mask starts kernels that have one.
std::string all_blocks() {
  std::string s;
  for (unsigned k = 1; k <= isa::kMaxKernel; ++k) s += "        BGN " + std::to_string(k) + "\n        TIC\n        END " + std::to_string(k) + "\n";
  return s;
}

// A random instruction the assembler accepts in the master's code (docs/reference/assembler.md, what it refuses that the
// VM would fault on): a first curve operand of its own (it may be written), TIC without its kernel, constant
// memory ranges over whole words.
isa::Instruction adjusted(isa::Instruction in) {
  const isa::Op op = in.op;
  if (in.count && in.operands[0].mode == isa::Mode::curve) {
    isa::CurveRef ref = in.operands[0].curve_ref();
    in.operands[0] = isa::Operand::curve({ref.index, ref.axis, -1});
  }
  if (op == isa::Op::TIC_N) in.count = 0;
  const std::string_view shape = isa::row(op).shape;
  for (size_t k = 0; k + 2 < in.count; ++k)
    if (shape[k] == 'M' && in.operands[k + 1].mode == isa::Mode::immediate && in.operands[k + 2].mode == isa::Mode::immediate) {
      const int32_t a = in.operands[k + 1].value(), b = in.operands[k + 2].value();
      if (a < 0 || b < 0) continue;
      const bool reversed = a > b;
      const int32_t lo = std::min(a, b) & ~3, hi = std::max(a, b) | 3;
      in.operands[k + 1] = isa::Operand::immediate(reversed ? hi : lo);
      in.operands[k + 2] = isa::Operand::immediate(reversed ? lo : hi);
    }
  return in;
}
isa::Instruction assemblable_instruction(isa::Op op, std::mt19937& rng) {
  for (int attempt = 0; attempt < 1000; ++attempt)
    if (isa::Instruction in = adjusted(test::random_instruction(op, rng)); !isa::validate(in)) return in;
  throw std::logic_error("no assemblable random instruction for " + std::string(isa::row(op).id));
}

void expect_disassembly_reassembles(const object::Program& program, const std::string& what) {
  const std::string text = disassemble(program);
  Result again = must_assemble(text, "disassembly.vasm");
  ASSERT_TRUE(again.ok()) << what;
  EXPECT_EQ(object::write(*again.program), object::write(program)) << what << "\n" << text;
}

TEST(RoundTrip, EveryRowAssemblesFromItsListingFormToTheSameWords) {
  std::mt19937 rng(5);
  for (size_t row = 0; row < isa::kRowCount; ++row) {
    for (int trial = 0; trial < 40; ++trial) {
      const isa::Instruction in = assemblable_instruction(static_cast<isa::Op>(row), rng);
      const std::string text = isa::format(in);
      Result r = must_assemble(kWideOpen + "        " + text + "\n" + all_blocks());
      ASSERT_TRUE(r.ok()) << isa::kRows[row].id;
      const std::vector<uint32_t> words = isa::encode(in);
      ASSERT_GE(r.program->code.size(), words.size());
      EXPECT_EQ(std::vector<uint32_t>(r.program->code.begin(), r.program->code.begin() + static_cast<ptrdiff_t>(words.size())), words) << text;
      // The disassembler prints the same listing text back, and that reassembles identically.
      const std::string listing = disassemble(*r.program);
      EXPECT_NE(listing.find("        " + text + "\n"), std::string::npos) << listing;
      expect_disassembly_reassembles(*r.program, text);
    }
  }
}

// The call form of thesis 5.4: MNEMONIC(a.b.c, d) with '.' or ',' between operands.
std::string call_form(const isa::Instruction& in, std::mt19937& rng) {
  std::string s = std::string(isa::row(in.op).mnemonic) + "(";
  for (size_t k = 0; k < in.count; ++k) {
    if (k) s += rng() % 2 ? "." : ", ";
    s += isa::format_operand(in.operands[k]);
  }
  return s + ")";
}

TEST(RoundTrip, CallFormAndListingFormGiveIdenticalWords) {
  std::mt19937 rng(11);
  for (size_t row = 0; row < isa::kRowCount; ++row) {
    for (int trial = 0; trial < 20; ++trial) {
      const isa::Instruction in = assemblable_instruction(static_cast<isa::Op>(row), rng);
      Result listing = must_assemble(kWideOpen + "        " + isa::format(in) + "\n" + all_blocks());
      Result call = must_assemble(kWideOpen + "        " + call_form(in, rng) + "\n" + all_blocks());
      ASSERT_TRUE(listing.ok() && call.ok());
      EXPECT_EQ(call.program->code, listing.program->code) << call_form(in, rng);
    }
  }
}

TEST(RoundTrip, ThesisExamplesAssembleAndDisassembleIdentically) {
  size_t examples = 0;
  for (const auto& entry : std::filesystem::directory_iterator(VEPRO_EXAMPLES_DIR)) {
    if (entry.path().extension() != ".vasm") continue;
    if (entry.path().stem().string().ends_with("-data")) continue;  // the data a listing INCLUDEs, not a program
    ++examples;
    Result r = assemble_file(entry.path().string(), testing::thesis_options());
    for (const Diagnostic& d : r.diagnostics) EXPECT_NE(d.severity, Diagnostic::Severity::error) << format(d);
    ASSERT_TRUE(r.ok()) << entry.path();
    EXPECT_FALSE(r.program->lines.empty());
    expect_disassembly_reassembles(*r.program, entry.path().string());
    auto back = object::read(object::write(*r.program));
    ASSERT_TRUE(back) << back.error().message();
    EXPECT_EQ(*back, *r.program);
  }
  EXPECT_EQ(examples, 4u);  // Tables 5-3, 5-5, 5-9 and the two-kernel cut of 5-5
}

TEST(RoundTrip, SafeZDeclarationIsStoredAndDisassembled) {
  Result r = must_assemble("Zup DEF R(6)\n        SFZ Zup\n        END\n");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.program->config.sfz, 6u);
  EXPECT_NE(disassemble(*r.program).find("SFZ R(6)\n"), std::string::npos);
  expect_disassembly_reassembles(*r.program, "SFZ Zup");
  Result none = must_assemble("        END\n");
  ASSERT_TRUE(none.ok());
  EXPECT_EQ(none.program->config.sfz, 0u);
  EXPECT_EQ(disassemble(*none.program).find("SFZ"), std::string::npos);
}

TEST(RoundTrip, EntryDeclarationsAreStoredAndDisassembled) {
  Result r = must_assemble("Top DEF R(17)\n        SCZ R(9)\n        SMT Top\n        SHX R(18)\n        END\n");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.program->config.smt, 17u);
  EXPECT_EQ(r.program->config.shx, 18u);
  const std::string text = disassemble(*r.program);
  EXPECT_NE(text.find("SMT R(17)\n"), std::string::npos) << text;
  EXPECT_NE(text.find("SHX R(18)\n"), std::string::npos) << text;
  expect_disassembly_reassembles(*r.program, "SMT Top");
  // Without a clearance plane they mean nothing: refused.
  EXPECT_FALSE(assemble("        SMT R(17)\n        END\n", "test.vasm").ok());
}

TEST(RoundTrip, TableFiveFiveHasFourKernelBlocks) {
  Result r = assemble_file(std::string(VEPRO_EXAMPLES_DIR) + "/table5-5.vasm");
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r.program->blocks.size(), 4u);
  for (uint32_t k = 0; k < 4; ++k) EXPECT_EQ(r.program->blocks[k].kernel, k + 1);
  EXPECT_EQ(r.program->code_origin, 0x20E0u);
  EXPECT_EQ(r.program->entry, 0x20E0u);
}

// A random program using names, labels, compound operands, data, blocks and both operand forms.
std::string random_program(std::mt19937& rng) {
  auto pick = [&](int n) { return static_cast<int>(rng() % static_cast<unsigned>(n)); };
  std::string s = kWideOpen;
  s += "        FPL " + std::to_string(pick(4)) + "\n";
  if (pick(2)) s += "        SFZ R(" + std::to_string(1 + pick(1022)) + ")\n";
  const int equs = 1 + pick(5), defs = 1 + pick(5), labels = 1 + pick(6);
  for (int k = 0; k < equs; ++k) s += "E" + std::to_string(k) + " EQU " + std::to_string(0x40 * k) + "\n";
  for (int k = 0; k < defs; ++k) s += "D" + std::to_string(k) + " DEF R(" + std::to_string(1 + pick(900)) + ")\n";
  for (int k = 0; k < equs; ++k)
    if (pick(2)) {
      s += "        DATA E" + std::to_string(k);
      for (int w = 0, n = 1 + pick(16); w < n; ++w) s += ", " + std::to_string(static_cast<int32_t>(rng()));
      s += "\n";
    }
  s += "        ORG " + std::to_string(0x1000 + 4 * pick(64)) + "\n";
  std::vector<bool> placed(static_cast<size_t>(labels), false);
  const int lines = 5 + pick(40);
  for (int line = 0; line < lines; ++line) {
    if (pick(5) == 0) {
      int l = pick(labels);
      if (!placed[static_cast<size_t>(l)]) {
        placed[static_cast<size_t>(l)] = true;
        s += "L" + std::to_string(l) + ":";
      }
    }
    switch (pick(6)) {
      case 0: s += "        ADD D" + std::to_string(pick(defs)) + ",E" + std::to_string(pick(equs)) + "*" + std::to_string(pick(9)) + "\n"; break;
      case 1: s += "        MOV D" + std::to_string(pick(defs)) + ",C(1.1),D" + std::to_string(pick(defs)) + "-" + std::to_string(pick(5)) + "\n"; break;
      case 2: s += "        JMP L" + std::to_string(pick(labels)) + "\n"; break;
      case 3: s += "        MOV(D" + std::to_string(pick(defs)) + ", E" + std::to_string(pick(equs)) + ")\n"; break;
      default: {
        const isa::Instruction in = assemblable_instruction(static_cast<isa::Op>(pick(static_cast<int>(isa::kRowCount))), rng);
        s += "        " + (pick(2) ? isa::format(in) : call_form(in, rng)) + "\n";
      }
    }
  }
  s += "        END\n";
  for (int l = 0; l < labels; ++l)
    if (!placed[static_cast<size_t>(l)]) s += "L" + std::to_string(l) + ": RTS\n";
  for (unsigned b = 1; b <= isa::kMaxKernel; ++b)  // every kernel, for the random STA masks
    s += "        BGN " + std::to_string(b) + "\n        TIC " + (pick(2) ? std::to_string(b) : std::string()) + "\n        END " + std::to_string(b) + "\n";
  return s;
}

TEST(RoundTrip, RandomProgramsDisassembleAndReassembleIdentically) {
  std::mt19937 rng(2026);
  for (int trial = 0; trial < 300; ++trial) {
    const std::string source = random_program(rng);
    Result r = must_assemble(source, "random.vasm");
    ASSERT_TRUE(r.ok());
    expect_disassembly_reassembles(*r.program, source);
  }
}

}  // namespace
}  // namespace vepro::assembler
