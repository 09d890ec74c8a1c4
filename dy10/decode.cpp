// ΔY10 decoding around the decoder cores: header checks, the field ends after the last sample, the one-shot call.
#include "bits.h"
#include "dy10.h"
#include "image.h"

#include <fmt/format.h>

#include <algorithm>
#include <string_view>

namespace vepro::dy10 {
namespace detail {

// Positions are given as the word counted from the image's first word and the bit counted from that word's MSB.
void fail_at(uint64_t field_word, uint64_t bit, std::string_view field, std::string reason) {
  throw Error(fmt::format("word {} bit {} ({}): {}", field_word + bit / 32, bit % 32, field, reason));
}

namespace {

uint64_t words_for(uint64_t bits) { return (bits + 31) / 32; }

// Reads `count` padding bits and checks they all equal `bit`.
void check_padding(detail::BitReader& reader, uint64_t field_word, int count, bool bit, std::string_view field) {
  const uint64_t at = reader.position();
  uint64_t value = 0;
  if (!reader.read(count, value)) fail_at(field_word, at, field, "padding runs past the end of the words given");
  const uint64_t expected = bit ? (uint64_t{1} << count) - 1 : 0;
  if (value != expected)
    fail_at(field_word, at, field, fmt::format("the {} padding bits must all be {}", count, bit ? 1 : 0));
}
}  // namespace

Layout parse_header(std::span<const uint32_t> words) {
  const uint64_t size = words.size();
  if (size < kHeaderWords)
    throw Error(fmt::format("word {}: image truncated: the header needs 3 words, {} given", size, size));
  Layout layout;
  layout.image = words.data();
  layout.available = size;
  layout.order = static_cast<int>(words[0] >> 28);
  layout.samples = words[0] & kMaxSamples;
  layout.lf_words = words[1];
  layout.zf_index = words[2];
  const uint64_t n = layout.order;

  if (size < kHeaderWords + n)
    throw Error(fmt::format("word {}: image truncated: order {} needs {} IC words, {} given", size, n, n,
                            size - kHeaderWords));
  for (uint64_t j = 0; j < n; ++j) {
    layout.ic[j] = static_cast<int32_t>(words[kHeaderWords + j]);
    if (j >= layout.samples && layout.ic[j] != 0)
      throw Error(fmt::format("word {} (IC[{}]): must be 0 in an image of {} samples", kHeaderWords + j, j,
                              layout.samples));
  }
  const uint64_t sf_start = kHeaderWords + n + 2 * uint64_t{layout.lf_words};
  if (sf_start > size)
    throw Error(fmt::format("word 1: {} LF words and as many AF words end at word {}, past the {} words given",
                            layout.lf_words, sf_start, size));
  if (layout.zf_index < sf_start)
    throw Error(fmt::format("word 2: ZF index {} points before the end of LF/AF (word {})", layout.zf_index, sf_start));
  if (layout.zf_index > size)
    throw Error(fmt::format("word 2: ZF index {} points past the {} words given", layout.zf_index, size));
  return layout;
}

uint64_t finish(const Layout& layout, const State& state) {
  // LF and AF: what follows the last item is less than a word of padding.
  const uint64_t field_bits = uint64_t{layout.lf_words} * 32;
  const uint64_t pad = field_bits - state.item_bit;
  if (pad >= 32)
    fail_at(layout.lf_start(), state.item_bit, "LF",
            fmt::format("the items end here but LF/AF claim {} words each", layout.lf_words));
  BitReader lf(layout.image + layout.lf_start(), layout.image + layout.af_start(), state.item_bit);
  BitReader af(layout.image + layout.af_start(), layout.image + layout.sf_start(), state.item_bit);
  // The padding complements the last item's bits; item 0 (1s) is even, so an odd count ends on 1s.
  check_padding(lf, layout.lf_start(), static_cast<int>(pad), state.items % 2 == 0, "LF");
  check_padding(af, layout.af_start(), static_cast<int>(pad), false, "AF");

  if (layout.sf_words() != words_for(state.sf_bit))
    throw Error(fmt::format("word 2: SF runs from word {} to the ZF index {} ({} words) but {} signs need {}",
                            layout.sf_start(), layout.zf_index, layout.sf_words(), state.sf_bit,
                            words_for(state.sf_bit)));
  BitReader sf(layout.image + layout.sf_start(), layout.image + layout.zf_index, state.sf_bit);
  check_padding(sf, layout.sf_start(), static_cast<int>(layout.sf_words() * 32 - state.sf_bit), false, "SF");

  const uint64_t zf_words = words_for(state.zf_bit);
  BitReader zf(layout.image + layout.zf_index, layout.image + layout.available, state.zf_bit);
  check_padding(zf, layout.zf_index, static_cast<int>(zf_words * 32 - state.zf_bit), false, "ZF");
  return layout.zf_index + zf_words;
}

std::vector<int64_t> decode_all(const Layout& layout, State& state) {
  // Grow chunk by chunk so a header that lies about L fails before its memory is touched.
  constexpr uint32_t kChunk = 1u << 16;
  std::vector<int64_t> samples;
  samples.reserve(layout.samples);
  while (state.sample < layout.samples) {
    const uint32_t count = std::min(kChunk, layout.samples - state.sample);
    const std::size_t old = samples.size();
    samples.resize(old + count);
    decode_samples(layout, state, samples.data() + old, count);
  }
  return samples;
}

}  // namespace detail

Decoded decode(std::span<const uint32_t> words) {
  const detail::Layout layout = detail::parse_header(words);
  detail::State state;
  Decoded decoded;
  decoded.samples = detail::decode_all(layout, state);
  decoded.words_used = detail::finish(layout, state);
  return decoded;
}

}  // namespace vepro::dy10

