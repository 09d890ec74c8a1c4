// The VEPRO instruction set: the table rows, operand modes, and the encoding of one instruction in 32-bit words.
//
// An instruction is one header word followed by one word per present operand (docs/reference/isa.md):
//
//   header   31      24 23  21 20    18 17    15 14    12 11     9 8      6 5      3 2   0
//           +----------+------+--------+--------+--------+--------+--------+--------+-----+
//           |  opcode  | count| mode 0 | mode 1 | mode 2 | mode 3 | mode 4 | mode 5 |  0  |
//           +----------+------+--------+--------+--------+--------+--------+--------+-----+
//   opcode = row index in instructions.def; count = operands present; mode k of operand k (0 when absent).
//
//   curve    31                 19 18      14 13    10 9            0
//           +---------------------+----------+--------+--------------+
//           |          0          | kernel+1 |  axis  | curve index  |
//           +---------------------+----------+--------+--------------+
//   kernel+1 = 0 for the executing kernel's own register, k+1 for Kk.C(i); axis 0 = the whole register.
//
// Other operand words: immediate = the signed 32-bit value; register = index 0..1023; memory and code =
// byte address (a multiple of 4); flag = index 0..7 in the order EF LT ZF GT OF UF LI OE.
#pragma once

#include "expected.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace vepro::isa {

inline constexpr unsigned kRegisterCount = 1024;
inline constexpr unsigned kCurveCount = 1024;
inline constexpr unsigned kScratchRegister = 0;     // R(0): intermediate results, the assembler's scratch
inline constexpr unsigned kStatusRegister = 1023;   // S lives in R(1023)'s low 8 bits; read-only to programs
inline constexpr unsigned kMaxKernel = 15;          // auxiliary kernels 1..15; the master is kernel 0
inline constexpr unsigned kMaxAxis = 15;
inline constexpr unsigned kMaxOperands = 6;
inline constexpr unsigned kWordBytes = 4;

enum class Op : uint8_t {
#define X(id, mnemonic, shape, summary) id,
#include "instructions.def"
#undef X
};

struct Row {
  std::string_view id;        // the C++ identifier, e.g. "MOV_RV"
  std::string_view mnemonic;  // e.g. "MOV"
  std::string_view shape;     // operand slot letters, e.g. "CCii"
  std::string_view summary;
  unsigned min_operands() const;
  unsigned max_operands() const { return static_cast<unsigned>(shape.size()); }
};

inline constexpr Row kRows[] = {
#define X(id, mnemonic, shape, summary) Row{#id, mnemonic, shape, summary},
#include "instructions.def"
#undef X
};
inline constexpr size_t kRowCount = std::size(kRows);
static_assert(kRowCount <= 256, "the opcode field is 8 bits");

inline const Row& row(Op op) { return kRows[static_cast<size_t>(op)]; }

// Accepted spellings that are not table mnemonics; the disassembler always prints the table mnemonic.
struct Alias {
  std::string_view alias;
  std::string_view mnemonic;
};
inline constexpr Alias kAliases[] = {{"CLR", "CLC"}};

// Status flags, bit 0..7 of S.
enum class Flag : uint8_t { EF, LT, ZF, GT, OF, UF, LI, OE };
inline constexpr std::string_view kFlagNames[] = {"EF", "LT", "ZF", "GT", "OF", "UF", "LI", "OE"};

// Declarations and directives: not instructions, they shape the program image (docs/reference/assembler.md).
struct Directive {
  std::string_view name;
  std::string_view syntax;
  std::string_view summary;
};
inline constexpr Directive kDirectives[] = {
    {"EQU", "label EQU expr", "names a memory address; the name as an operand means the word there"},
    {"DEF", "label DEF R(i)", "names a register"},
    {"BGN", "[label] BGN k", "starts the code block of kernel k (1..15); END k closes it"},
    {"DIM", "DIM n", "number of axes, 1..15"},
    {"DIO", "DIO n", "number of digital I/O channels, 0..64"},
    {"FPL", "FPL n", "fixed-point fraction bits of MUL, 0..31"},
    {"NCR", "NCR n", "number of curve registers, 1..1024"},
    {"SIL", "SIL n", "largest linear-interpolation step in counts, >= 1"},
    {"WOR", "WOR n", "word length in bytes; only 4 is supported"},
    {"SFZ", "SFZ R(i) | SFZ name", "the register (1..1022) holding the absolute Z that rapid moves rise to"},
    {"SCZ", "SCZ R(i) | SCZ name", "the register holding the clearance plane: rapids end there, every move below it is a feed move"},
    {"SLK", "SLK R(i) | SLK name", "the register holding the longest link the tool makes at depth instead of retracting (counts, with SCZ)"},
    {"SRA", "SRA R(i) | SRA name", "the register holding the ramp of entries along closed pieces, counts of descent per 1000 of travel (with SCZ)"},
    {"SMT", "SMT R(i) | SMT name", "the register holding the Z of the material top at the next entry: an entry descends straight to just above it and ramps only below it (with SCZ)"},
    {"SHX", "SHX R(i) | SHX name", "the register holding the radius of helix entries where a ramp along a closed piece does not fit, counts; 0: such a piece is not cut (with SCZ)"},
    {"ORG", "ORG addr", "code address of the first instruction (once, before any instruction)"},
    {"ENTRY", "ENTRY label", "where the master kernel starts (default: the first instruction)"},
    {"DATA", "DATA addr, v1, v2, ...", "32-bit words into the memory image"},
    {"DATAFILE", "DATAFILE addr, \"file.csv\", column", "a CSV column of integers into the memory image"},
    {"DY10FILE", "DY10FILE addr, \"file.dy10\"", "a DY10 image file (little-endian words) into the memory image"},
    {"INCLUDE", "INCLUDE \"file.vasm\"", "assembles another source file in place"},
    {"LOC", "LOC \"file\", line, column | LOC", "the source position the line table records (written by disasm)"},
};

// How an operand word is interpreted; the numbering is part of the encoding.
enum class Mode : uint8_t { absent = 0, immediate = 1, reg = 2, memory = 3, curve = 4, flag = 5, code = 6 };
inline constexpr unsigned kModeInvalid = 7;

// "a register", "an immediate", ...: for messages.
std::string_view mode_name(Mode mode);

// The modes a shape letter accepts (bit m set = Mode m allowed); 0 for an unknown letter.
unsigned allowed_modes(char slot_letter);

struct CurveRef {
  unsigned index = 0;  // 0..1023
  unsigned axis = 0;   // 0 = the whole register, 1..15 = C(i.n)
  int kernel = -1;     // -1 = the executing kernel's own register, k = Kk.C(i)
};

struct Operand {
  Mode mode = Mode::absent;
  uint32_t word = 0;  // the operand word exactly as encoded

  static Operand immediate(int32_t value) { return {Mode::immediate, static_cast<uint32_t>(value)}; }
  static Operand reg(unsigned index) { return {Mode::reg, index}; }
  static Operand memory(uint32_t address) { return {Mode::memory, address}; }
  static Operand curve(CurveRef c);
  static Operand flag(Flag f) { return {Mode::flag, static_cast<uint32_t>(f)}; }
  static Operand code(uint32_t address) { return {Mode::code, address}; }

  int32_t value() const { return static_cast<int32_t>(word); }
  CurveRef curve_ref() const;
  bool operator==(const Operand&) const = default;
};

struct Instruction {
  Op op{};
  unsigned count = 0;  // operands present
  std::array<Operand, kMaxOperands> operands{};
  size_t size() const { return 1 + count; }  // in words
  bool operator==(const Instruction&) const = default;
};

struct DecodeError {
  size_t word_index;  // the word of `code` that is wrong (the header or one of its operands)
  std::string reason;
};

// Why the instruction is not valid (shape, modes, ranges, per-row rules), or nullopt when it is.
std::optional<std::string> validate(const Instruction& instruction);

// The header and operand words; `instruction` must be valid.
void encode(const Instruction& instruction, std::vector<uint32_t>& out);
std::vector<uint32_t> encode(const Instruction& instruction);

// Decodes and validates the instruction starting at code[pc].
Expected<Instruction, DecodeError> decode(std::span<const uint32_t> code, size_t pc);

// Names for operands in listings: return a symbol for (mode, word), or nullopt to print the number.
using SymbolLookup = std::function<std::optional<std::string_view>(Mode mode, uint32_t word)>;

// Canonical listing form, e.g. "MOV C(1.1),Rtab,0,199"; reassembles to the same words.
std::string format(const Instruction& instruction, const SymbolLookup& names = {});
std::string format_operand(const Operand& operand, const SymbolLookup& names = {});

// The rows with this mnemonic (exact, uppercase; aliases resolved), in table order; empty if none.
std::span<const Op> rows_of(std::string_view mnemonic);

}  // namespace vepro::isa
