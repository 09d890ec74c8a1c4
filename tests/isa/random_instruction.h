// Random valid instructions for round-trip tests: any row, operands drawn from what the row's shape allows.
#pragma once

#include "isa/isa.h"

#include <random>
#include <stdexcept>

namespace vepro::test {

inline isa::Operand random_operand(char letter, std::mt19937& rng) {
  using isa::Mode;
  std::vector<Mode> modes;
  for (unsigned m = 1; m < isa::kModeInvalid; ++m)
    if (isa::allowed_modes(letter) & (1u << m)) modes.push_back(static_cast<Mode>(m));
  auto pick = [&](uint32_t lo, uint32_t hi) { return std::uniform_int_distribution<uint32_t>(lo, hi)(rng); };
  switch (modes[pick(0, static_cast<uint32_t>(modes.size() - 1))]) {
    case Mode::immediate: {
      // Small values are the common case and pass the per-row ranges; large ones exercise the full word.
      int32_t v = pick(0, 3) ? static_cast<int32_t>(pick(0, 40)) : static_cast<int32_t>(pick(0, UINT32_MAX));
      return isa::Operand::immediate(v);
    }
    case Mode::reg: return isa::Operand::reg(pick(0, 1022));
    case Mode::memory: return isa::Operand::memory(pick(0, 0x3FFFFFFF) * 4);
    case Mode::curve: {
      int kernel = pick(0, 2) ? -1 : static_cast<int>(pick(0, isa::kMaxKernel));
      return isa::Operand::curve({pick(0, 1023), pick(0, isa::kMaxAxis), kernel});
    }
    case Mode::flag: return isa::Operand::flag(static_cast<isa::Flag>(pick(0, 7)));
    case Mode::code: return isa::Operand::code(pick(0, 0x3FFFFFFF) * 4);
    case Mode::absent: break;
  }
  throw std::logic_error("slot letter without modes");
}

// A valid instruction of `op` with a random number of operands within the row's range.
inline isa::Instruction random_instruction(isa::Op op, std::mt19937& rng) {
  const isa::Row& row = isa::row(op);
  for (int attempt = 0; attempt < 10000; ++attempt) {
    isa::Instruction in;
    in.op = op;
    in.count = std::uniform_int_distribution<unsigned>(row.min_operands(), row.max_operands())(rng);
    for (unsigned k = 0; k < in.count; ++k) in.operands[k] = random_operand(row.shape[k], rng);
    if (!isa::validate(in)) return in;
  }
  throw std::logic_error("no valid random instruction for " + std::string(row.id));
}

}  // namespace vepro::test
