// A small data set for the thesis' Table 5-3/5-5 programs: a hemisphere-like profile and an offset table.
#pragma once

#include <cmath>
#include <numbers>

#include "object/program.h"

namespace vepro::vm::testing {

// The memory layout of examples/thesis/table5-3.vasm: X0 Y0 Z0 DeltaY at 0x0..0xC, 100 offsets at 0x10,
// the base curve's 1000 X then 1000 Z words at 0x1A0 (a half circle of radius 20 mm in X/Z). Offset i is
// offset_step * (i % 7) counts; 0 gives the Handset's all-zero table (the base curve itself, every pass).
inline object::Segment thesis_memory(int offset_step = 50) {
  object::Segment s;
  s.address = 0;
  auto word = [](int64_t v) { return static_cast<uint32_t>(static_cast<int32_t>(v)); };
  s.words = {word(1000), word(0), word(30000), word(1000)};
  for (int i = 0; i < 100; ++i) s.words.push_back(word(offset_step * (i % 7)));
  std::vector<uint32_t> x, z;
  for (int k = 0; k < 1000; ++k) {
    double t = std::numbers::pi * k / 999.0;
    x.push_back(word(std::llround(25000 + 20000 * std::cos(t))));
    z.push_back(word(std::llround(20000 * std::sin(t))));
  }
  s.words.insert(s.words.end(), x.begin(), x.end());
  s.words.insert(s.words.end(), z.begin(), z.end());
  return s;
}

inline object::Program with_thesis_memory(object::Program p, int offset_step = 50) {
  p.memory.insert(p.memory.begin(), thesis_memory(offset_step));
  return p;
}

}  // namespace vepro::vm::testing
