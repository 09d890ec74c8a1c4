// The offset memo: a fingerprint of the base's values and pieces finds the entry, a whole comparison confirms it.
#include "vm/offset_memo.h"

#include "vm/vector_unit.h"

#include <algorithm>

namespace vepro::vm {

namespace {

uint64_t fingerprint(const periph::Curve& c) {
  uint64_t h = 1469598103934665603ull;  // FNV-1a over 32-bit words
  auto mix = [&h](uint64_t v) { h = (h ^ v) * 1099511628211ull; };
  mix(c.length());
  for (int a = 1; a <= periph::kMaxAxis; ++a) {
    if (!c.has_axis(a)) continue;
    mix(static_cast<uint64_t>(a) << 32);
    for (int32_t v : c.axis(a)) mix(static_cast<uint32_t>(v));
  }
  for (uint32_t s : c.piece_starts()) mix(s);
  return h;
}

}  // namespace

periph::Curve OffsetMemo::offset(const periph::Curve& base, int32_t radius) {
  const uint64_t key = fingerprint(base);
  {
    std::lock_guard lock(mutex_);
    for (const Base& b : bases_[key])
      if (b.curve == base)
        if (auto it = b.offsets.find(radius); it != b.offsets.end()) {
          ++hits_;
          return it->second;
        }
  }
  // Outside the lock: kernels on other threads may offset other curves meanwhile. Two kernels asking for the same
  // offset at once both compute it; the results are equal, the first one is kept.
  periph::Curve result = offset_curves(base, radius);
  std::lock_guard lock(mutex_);
  ++misses_;
  std::vector<Base>& same = bases_[key];
  auto it = std::find_if(same.begin(), same.end(), [&](const Base& b) { return b.curve == base; });
  if (it == same.end()) it = same.insert(same.end(), Base{base, {}});
  it->offsets.emplace(radius, result);
  return result;
}

uint64_t OffsetMemo::hits() const {
  std::lock_guard lock(mutex_);
  return hits_;
}

uint64_t OffsetMemo::misses() const {
  std::lock_guard lock(mutex_);
  return misses_;
}

}  // namespace vepro::vm
