// Fuzzes the ΔY10 decoder with arbitrary words, and encode -> decode identity on fuzzer-derived sequences.
#include "dy10/dy10.h"
#include "dy10/stream.h"

#include <cstdint>
#include <cstdlib>
#include <vector>

namespace {

using namespace vepro::dy10;

// Valid images can legitimately expand to 2^28 samples; the fuzzer looks at bugs, not at memory limits.
constexpr uint32_t kMaxFuzzSamples = 1u << 20;

void require(bool ok) {
  if (!ok) std::abort();
}

// Arbitrary words: decode must refuse with Error or accept an image that is exactly the encoder's output.
void fuzz_words(const uint8_t* data, std::size_t size) {
  std::vector<uint32_t> words(size / 4);  // the last size % 4 bytes cannot form a word
  for (std::size_t i = 0; i < words.size(); ++i)
    words[i] = uint32_t{data[4 * i]} | uint32_t{data[4 * i + 1]} << 8 | uint32_t{data[4 * i + 2]} << 16 |
               uint32_t{data[4 * i + 3]} << 24;
  if (!words.empty() && (words[0] & kMaxSamples) > kMaxFuzzSamples) return;
  Decoded decoded;
  try {
    decoded = decode(words);
  } catch (const Error&) {
    return;
  }
  require(decoded.words_used <= words.size());
  const std::vector<uint32_t> again = encode(decoded.samples, static_cast<int>(words[0] >> 28));
  require(again == std::vector<uint32_t>(words.begin(), words.begin() + decoded.words_used));
  if (decoded.samples.size() <= 4096) {
    Cursor cursor(words, 64);
    for (uint32_t k = static_cast<uint32_t>(decoded.samples.size()); k-- > 0;)
      require(cursor.at(k) == decoded.samples[k]);
  }
}

// A sequence from the bytes: each step adds a new delta or repeats the last, so runs, ramps and extremes occur.
void fuzz_sequence(const uint8_t* data, std::size_t size) {
  if (size == 0) return;
  const int order = data[0] % (kMaxOrder + 1);
  std::vector<int64_t> y;
  uint64_t value = 0, delta = 0;  // unsigned: wrapping is the point, extremes must occur
  for (std::size_t i = 1; i < size;) {
    const uint8_t step = data[i++];
    if (step & 0x80) {  // repeat the last delta 1..64 times: ramps, so zero runs at higher orders
      for (int r = 0; r <= (step & 0x3F); ++r) y.push_back(static_cast<int64_t>(value += delta));
      continue;
    }
    const int width = 1 << (step % 4);  // a new delta of 1, 2, 4 or 8 bytes, sign-extended
    uint64_t raw = 0;
    for (int b = 0; b < width && i < size; ++b, ++i) raw |= uint64_t{data[i]} << (8 * b);
    delta = static_cast<uint64_t>(static_cast<int64_t>(raw << (64 - 8 * width)) >> (64 - 8 * width));
    y.push_back(static_cast<int64_t>(value += delta));
  }
  std::vector<uint32_t> image;
  try {
    image = encode(y, order);
  } catch (const Error&) {
    return;  // outside the format's bounds at this order
  }
  const Decoded decoded = decode(image);
  require(decoded.samples == y && decoded.words_used == image.size());
  const auto sizes = image_words_by_order(y);
  require(sizes[order] && *sizes[order] == image.size());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  if (data[0] & 1)
    fuzz_sequence(data + 1, size - 1);
  else
    fuzz_words(data + 1, size - 1);
  return 0;
}
