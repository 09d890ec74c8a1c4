// Encoding, decoding, validation and listing text of single VEPRO instructions, all driven by the row table.
#include "isa.h"

#include <map>

namespace vepro::isa {
namespace {

constexpr unsigned bit(Mode m) { return 1u << static_cast<unsigned>(m); }

constexpr unsigned kCurveIndexBits = 10, kAxisBits = 4, kKernelBits = 5;
constexpr unsigned kAxisShift = kCurveIndexBits, kKernelShift = kAxisShift + kAxisBits;
constexpr unsigned kCurveUsedBits = kKernelShift + kKernelBits;

bool is_optional(char letter) { return letter >= 'a' && letter <= 'z'; }

std::string hex(uint32_t v) {
  static constexpr char digits[] = "0123456789ABCDEF";
  std::string s = "0x";
  bool started = false;
  for (int shift = 28; shift >= 0; shift -= 4) {
    unsigned d = (v >> shift) & 0xF;
    if (d != 0 || started || shift == 0) {
      s += digits[d];
      started = true;
    }
  }
  return s;
}

std::optional<std::string> check_mask(const Operand& op, const char* what) {
  if (op.mode != Mode::immediate) return std::nullopt;
  if (op.word == 0 || op.word > (1u << kMaxKernel) - 1)
    return std::string(what) + " mask " + std::to_string(op.value()) + " selects no kernel or one beyond 15 (must be 1..0x7FFF)";
  return std::nullopt;
}

std::optional<std::string> check_kernel(const Operand& op) {
  if (op.mode == Mode::immediate && (op.value() < 1 || op.value() > static_cast<int>(kMaxKernel)))
    return "kernel number " + std::to_string(op.value()) + " is outside 1..15";
  return std::nullopt;
}

std::optional<std::string> check_bit_range(const Operand& first, const Operand& last) {
  if (first.mode != Mode::immediate || last.mode != Mode::immediate) return std::nullopt;
  if (last.value() < first.value()) return "bit range " + std::to_string(first.value()) + ".." + std::to_string(last.value()) + " ends before it starts";
  if (last.value() - first.value() >= 32) return "bit range " + std::to_string(first.value()) + ".." + std::to_string(last.value()) + " is wider than one 32-bit register";
  return std::nullopt;
}

// Rules of single rows that the shape letters cannot express.
std::optional<std::string> check_row(const Instruction& in) {
  const auto& o = in.operands;
  switch (in.op) {
    case Op::STA_N: return check_mask(o[0], "STA");
    case Op::TER_N: return check_mask(o[0], "TER");
    case Op::WAI_N: return in.count ? check_mask(o[0], "WAI") : std::nullopt;
    case Op::TIC_N: return in.count ? check_kernel(o[0]) : std::nullopt;
    case Op::END_N: return check_kernel(o[0]);
    case Op::BIT_RI:
      if (o[1].mode == Mode::immediate && o[1].value() > 31) return "bit number " + std::to_string(o[1].value()) + " is outside 0..31";
      return std::nullopt;
    case Op::MOV_RCII: return check_bit_range(o[2], o[3]);
    case Op::MOV_CIIR: return check_bit_range(o[1], o[2]);
    case Op::MOV_CIN:
      if (o[2].word > 1) return "a bit can only be set to 0 or 1, not " + std::to_string(o[2].value());
      return std::nullopt;
    case Op::MOV_RV: case Op::MOV_RCI: case Op::CLC_R: case Op::ADD_RV: case Op::MUL_RV:
    case Op::NEG_R: case Op::ABS_R: case Op::DEC_R: case Op::INC_R:
      if (o[0].word == kStatusRegister) return "R(1023) holds the status register S, which programs cannot write";
      return std::nullopt;
    default: return std::nullopt;
  }
}

std::optional<std::string> check_operand(const Operand& op, char letter, size_t slot) {
  auto where = [slot] { return "operand " + std::to_string(slot + 1); };  // built only on failure
  if (!(allowed_modes(letter) & bit(op.mode)))
    return where() + " cannot be " + std::string(mode_name(op.mode)) + " (slot '" + letter + "')";
  switch (op.mode) {
    case Mode::reg:
      if (op.word >= kRegisterCount) return where() + ": register index " + std::to_string(op.word) + " is outside 0..1023";
      break;
    case Mode::memory:
    case Mode::code:
      if (op.word % kWordBytes) return where() + ": address " + hex(op.word) + " is not a multiple of 4";
      break;
    case Mode::curve:
      if (op.word >> kCurveUsedBits) return where() + ": curve word " + hex(op.word) + " has reserved bits set";
      if (((op.word >> kKernelShift) & 31) > kMaxKernel + 1) return where() + ": kernel qualifier beyond K15";
      break;
    case Mode::flag:
      if (op.word >= std::size(kFlagNames)) return where() + ": flag index " + std::to_string(op.word) + " is outside 0..7";
      break;
    case Mode::immediate:
      if ((letter == 'I' || letter == 'i') && op.value() < 0)
        return where() + ": index " + std::to_string(op.value()) + " is negative";
      break;
    case Mode::absent: break;
  }
  return std::nullopt;
}

}  // namespace

std::string_view mode_name(Mode mode) {
  switch (mode) {
    case Mode::absent: return "absent";
    case Mode::immediate: return "an immediate";
    case Mode::reg: return "a register";
    case Mode::memory: return "a memory word";
    case Mode::curve: return "a curve register";
    case Mode::flag: return "a flag";
    case Mode::code: return "a code address";
  }
  return "an invalid mode";
}

unsigned Row::min_operands() const {
  unsigned n = 0;
  for (char c : shape) n += !is_optional(c);
  return n;
}

unsigned allowed_modes(char slot_letter) {
  switch (slot_letter) {
    case 'R': case 'r': return bit(Mode::reg);
    case 'V': case 'v': return bit(Mode::reg) | bit(Mode::immediate) | bit(Mode::memory);
    case 'I': case 'i': return bit(Mode::reg) | bit(Mode::immediate);
    case 'N': case 'n': return bit(Mode::immediate);
    case 'M': case 'm': return bit(Mode::memory);
    case 'C': case 'c': return bit(Mode::curve);
    case 'F': case 'f': return bit(Mode::flag);
    case 'L': case 'l': return bit(Mode::code);
    default: return 0;
  }
}

Operand Operand::curve(CurveRef c) {
  uint32_t qualifier = c.kernel < 0 ? 0u : static_cast<uint32_t>(c.kernel) + 1;
  return {Mode::curve, c.index | c.axis << kAxisShift | qualifier << kKernelShift};
}

CurveRef Operand::curve_ref() const {
  unsigned qualifier = (word >> kKernelShift) & ((1u << kKernelBits) - 1);
  return {word & ((1u << kCurveIndexBits) - 1), (word >> kAxisShift) & ((1u << kAxisBits) - 1),
          static_cast<int>(qualifier) - 1};
}

std::optional<std::string> validate(const Instruction& in) {
  if (static_cast<size_t>(in.op) >= kRowCount) return "opcode " + std::to_string(static_cast<unsigned>(in.op)) + " is not in the instruction table";
  const Row& r = row(in.op);
  if (in.count < r.min_operands() || in.count > r.max_operands())
    return std::string(r.mnemonic) + " (" + std::string(r.id) + ") takes " + std::to_string(r.min_operands()) +
           (r.min_operands() == r.max_operands() ? "" : ".." + std::to_string(r.max_operands())) + " operands, not " +
           std::to_string(in.count);
  for (size_t k = 0; k < kMaxOperands; ++k) {
    if (k >= in.count) {
      if (in.operands[k].mode != Mode::absent || in.operands[k].word != 0) return "operand " + std::to_string(k + 1) + " is present beyond the count";
      continue;
    }
    if (auto e = check_operand(in.operands[k], r.shape[k], k)) return std::string(r.mnemonic) + ": " + *e;
  }
  if (auto e = check_row(in)) return std::string(r.mnemonic) + ": " + *e;
  return std::nullopt;
}

void encode(const Instruction& in, std::vector<uint32_t>& out) {
  uint32_t header = static_cast<uint32_t>(in.op) << 24 | static_cast<uint32_t>(in.count) << 21;
  for (size_t k = 0; k < in.count; ++k) header |= static_cast<uint32_t>(in.operands[k].mode) << (18 - 3 * k);
  out.push_back(header);
  for (size_t k = 0; k < in.count; ++k) out.push_back(in.operands[k].word);
}

std::vector<uint32_t> encode(const Instruction& in) {
  std::vector<uint32_t> words;
  encode(in, words);
  return words;
}

Expected<Instruction, DecodeError> decode(std::span<const uint32_t> code, size_t pc) {
  if (pc >= code.size()) return unexpected(DecodeError{pc, "the code ends before this instruction"});
  const uint32_t header = code[pc];
  Instruction in;
  const unsigned opcode = header >> 24;
  if (opcode >= kRowCount) return unexpected(DecodeError{pc, "opcode " + std::to_string(opcode) + " is not in the instruction table"});
  in.op = static_cast<Op>(opcode);
  in.count = (header >> 21) & 7;
  if (header & 7) return unexpected(DecodeError{pc, "reserved header bits 2..0 are not zero"});
  if (in.count > kMaxOperands) return unexpected(DecodeError{pc, "operand count " + std::to_string(in.count) + " exceeds 6"});
  if (code.size() - pc - 1 < in.count) return unexpected(DecodeError{pc, "the code ends inside this instruction's operands"});
  for (size_t k = 0; k < kMaxOperands; ++k) {
    const unsigned mode = (header >> (18 - 3 * k)) & 7;
    if (k >= in.count) {
      if (mode != 0) return unexpected(DecodeError{pc, "operand mode " + std::to_string(k + 1) + " is set beyond the operand count"});
      continue;
    }
    if (mode == static_cast<unsigned>(Mode::absent) || mode == kModeInvalid)
      return unexpected(DecodeError{pc, "operand " + std::to_string(k + 1) + " has invalid mode " + std::to_string(mode)});
    in.operands[k] = {static_cast<Mode>(mode), code[pc + 1 + k]};
  }
  if (auto e = validate(in)) return unexpected(DecodeError{pc, *e});
  return in;
}

std::string format_operand(const Operand& op, const SymbolLookup& names) {
  if (names && op.mode != Mode::immediate && op.mode != Mode::curve && op.mode != Mode::flag)
    if (auto name = names(op.mode, op.word)) return std::string(*name);
  switch (op.mode) {
    case Mode::immediate: return std::to_string(op.value());
    case Mode::reg: {
      std::string s = "R(";
      s += std::to_string(op.word);
      s += ')';
      return s;
    }
    case Mode::memory: return '@' + hex(op.word);
    case Mode::code: return hex(op.word);
    case Mode::flag: return op.word < std::size(kFlagNames) ? std::string(kFlagNames[op.word]) : "?";
    case Mode::curve: {
      const CurveRef c = op.curve_ref();
      std::string s;
      if (c.kernel >= 0) {
        s += 'K';
        s += std::to_string(c.kernel);
        s += '.';
      }
      s += "C(";
      s += std::to_string(c.index);
      if (c.axis) {
        s += '.';
        s += std::to_string(c.axis);
      }
      s += ')';
      return s;
    }
    case Mode::absent: break;
  }
  return "?";
}

std::string format(const Instruction& in, const SymbolLookup& names) {
  std::string s(row(in.op).mnemonic);
  for (size_t k = 0; k < in.count; ++k) {
    s += k == 0 ? ' ' : ',';
    s += format_operand(in.operands[k], names);
  }
  return s;
}

std::span<const Op> rows_of(std::string_view mnemonic) {
  static const auto table = [] {
    std::map<std::string_view, std::vector<Op>, std::less<>> t;
    for (size_t i = 0; i < kRowCount; ++i) t[kRows[i].mnemonic].push_back(static_cast<Op>(i));
    for (const Alias& a : kAliases) t[a.alias] = t[a.mnemonic];
    return t;
  }();
  auto it = table.find(mnemonic);
  if (it == table.end()) return {};
  return it->second;
}

}  // namespace vepro::isa
