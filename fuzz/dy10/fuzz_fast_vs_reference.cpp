// Differential fuzzing of the ΔY10 decoder cores: the fast decoder and the reference must agree on every input.
#include "tests/dy10/fast_vs_reference.h"

#include <cstdint>
#include <cstdlib>
#include <vector>

namespace {

constexpr uint32_t kMaxFuzzSamples = 1u << 20;  // valid images may claim 2^28 samples; memory is not the point

}  // namespace

// Byte 0 picks the call size (1..256 samples, or the whole image); the rest are little-endian words.
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const uint32_t chunk = data[0] == 0 ? UINT32_MAX : data[0];
  std::vector<uint32_t> words((size - 1) / 4);
  for (std::size_t i = 0; i < words.size(); ++i) {
    const uint8_t* p = data + 1 + 4 * i;
    words[i] = uint32_t{p[0]} | uint32_t{p[1]} << 8 | uint32_t{p[2]} << 16 | uint32_t{p[3]} << 24;
  }
  if (!words.empty() && (words[0] & vepro::dy10::kMaxSamples) > kMaxFuzzSamples) return 0;
  if (!vepro::dy10::testing::difference(words, chunk).empty()) std::abort();
  return 0;
}
