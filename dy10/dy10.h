// ΔY10 codec: encodes integer trajectories as the bit-exact memory image of Fig. 6-4 and decodes them back.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace vepro::dy10 {

inline constexpr int kMaxOrder = 15;
inline constexpr uint32_t kMaxSamples = (1u << 28) - 1;  // L lives in the low 28 bits of w0
inline constexpr int kHeaderWords = 3;

// Every refusal of the codec: input outside the format's bounds, or an image that is corrupt or lies.
struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// One image of `samples` at difference order `order` (0..15). Throws Error when L >= 2^28, an IC does not
// fit int32, or a difference overflows int64.
std::vector<uint32_t> encode(std::span<const int64_t> samples, int order);

// Image size in words for every order, or nullopt where that order is refused; one pass over the samples.
std::array<std::optional<uint64_t>, kMaxOrder + 1> image_words_by_order(std::span<const int64_t> samples);

// The smallest image over all orders the input allows (ties go to the lower order).
std::vector<uint32_t> encode_auto(std::span<const int64_t> samples);

struct Decoded {
  std::vector<int64_t> samples;
  uint64_t words_used = 0;  // the image's length; `words` may continue past it
};

// Decodes the image at the start of `words`. Accepts exactly the images `encode` produces and throws Error,
// naming the word and bit, for anything else (truncated, inconsistent counts, non-canonical fields, overflow).
Decoded decode(std::span<const uint32_t> words);

struct ImageInfo {
  int order = 0;
  uint32_t samples = 0;      // L
  uint32_t lf_words = 0;     // w1: LF words, AF has as many
  uint32_t zf_index = 0;     // w2: first ZF word
  std::vector<int32_t> ic;   // the n initial conditions
  uint64_t items = 0;        // AF/LF items (non-zero values, lone zeros, zero runs)
  uint64_t lf_bits = 0;      // bits in LF (= AF) without padding
  uint64_t sf_bits = 0;      // non-zero values
  uint64_t zf_bits = 0;
  uint64_t zero_runs = 0;    // runs of >= 2 zeros
  uint64_t sf_words = 0, zf_words = 0, total_words = 0;
  uint64_t differences = 0;  // |D| = max(L - n, 0)
  double entropy_bits = 0;   // order-0 entropy of D, bits per item of D
  int min_sample_bytes = 0;  // smallest two's-complement byte width holding every sample (0 for L = 0)
};

// Header, field sizes and the statistics `vepro dy10 info` prints; validates the image like decode.
ImageInfo image_info(std::span<const uint32_t> words);

// The n-th backward differences D[k] = (∇^n y)[k], k = n..L-1, as the encoder sees them (throws Error on
// int64 overflow). Used for statistics and the benchmark's comparison data.
std::vector<int64_t> differences(std::span<const int64_t> samples, int order);

}  // namespace vepro::dy10
