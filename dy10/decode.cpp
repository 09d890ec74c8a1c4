// ΔY10 decoder: validates the header, reads LF/AF/SF/ZF with word-wide bit buffers and integrates in 64-bit.
#include "bits.h"
#include "dy10.h"
#include "image.h"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <string_view>
#include <utility>

namespace vepro::dy10 {
namespace detail {
namespace {

// Positions are given as the word counted from the image's first word and the bit counted from that word's MSB.
[[noreturn]] [[gnu::cold]] void fail_at(uint64_t field_word, uint64_t bit, std::string_view field, std::string reason) {
  throw Error(fmt::format("word {} bit {} ({}): {}", field_word + bit / 32, bit % 32, field, reason));
}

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

// The decoder proper, with the order fixed at compile time so the accumulator cascade unrolls into registers.
template <int N>
void decode_order(const Layout& layout, State& state, int64_t* out, uint32_t count) {
  std::array<int64_t, N> acc;
  std::copy_n(state.acc.begin(), N, acc.begin());
  uint32_t done = 0;
  const uint32_t first = state.sample;  // sample first + done comes next

  auto overflow = [&] {
    throw Error(fmt::format("sample {}: the value overflows the 64-bit accumulators", first + done));
  };

  // Samples 0..n-1 come from the ICs: IC[k] enters at level k and cascades down.
  for (; done < count && first + done < static_cast<uint32_t>(N); ++done) {
    const int k = static_cast<int>(first + done);
    acc[k] = layout.ic[k];
    for (int j = k - 1; j >= 0; --j)
      if (__builtin_add_overflow(acc[j], acc[j + 1], &acc[j])) overflow();
    out[done] = acc[0];
  }

  // One D value through the n accumulators; returns true on overflow.
  auto integrate = [&](int64_t d, int64_t& y) {
    if constexpr (N == 0) {
      y = d;  // order 0 has no accumulators: D is y
      return false;
    } else {
      bool overflowed = __builtin_add_overflow(acc[N - 1], d, &acc[N - 1]);
      for (int j = N - 2; j >= 0; --j) overflowed |= __builtin_add_overflow(acc[j], acc[j + 1], &acc[j]);
      y = acc[0];
      return overflowed;
    }
  };

  const uint32_t* image = layout.image;
  BitReader lf(image + layout.lf_start(), image + layout.af_start(), state.item_bit);
  BitReader af(image + layout.af_start(), image + layout.sf_start(), state.item_bit);
  BitReader sf(image + layout.sf_start(), image + layout.zf_index, state.sf_bit);
  BitReader zf(image + layout.zf_index, image + layout.available, state.zf_bit);
  uint64_t items = state.items;
  uint64_t run_left = state.run_left;
  bool last_was_zero = state.last_was_zero;

  while (done < count) {
    if (run_left > 0) {
      const uint32_t zeros = static_cast<uint32_t>(std::min<uint64_t>(run_left, count - done));
      for (uint32_t i = 0; i < zeros; ++i)
        if (integrate(0, out[done + i])) overflow();
      done += zeros;
      run_left -= zeros;
      continue;
    }

    // Fast path: items of at most 32 bits, values without a branch on their sign, zero runs that end inside
    // this call. Anything else (long items, field ends, errors) falls through to the general path below.
    uint64_t flip = (items & 1) == 0 ? ~uint64_t{0} : 0;  // all ones while the next item's LF bits are 1
    while (done < count) {
      // LF and AF sit at the same bit of fields of the same size, so one test serves both.
      if (lf.available() <= 32) {
        lf.refill();
        af.refill();
        if (lf.available() <= 32) break;
      }
      if (sf.available() == 0) {
        sf.refill();
        if (sf.available() == 0) break;
      }
      const int length = std::countl_zero(lf.buffer() ^ flip);
      if (static_cast<unsigned>(length - 1) >= 32) break;  // 0 (a first item of 0s) or long: general path
      const uint64_t amplitude = af.buffer() >> (64 - length);
      const bool zero = amplitude == 0;
      // A value's leading bit is AF's next bit. Bitwise, not short-circuit: zeros and values alternate
      // unpredictably, so no branch on which it is.
      const bool leading_one = af.buffer() >> 63;
      if ((!leading_one) & (!zero | last_was_zero)) break;
      if (zero & (length > 1)) {
        if (zf.available() < length) {
          zf.refill();
          if (zf.available() < length) break;
        }
        const uint64_t zeros = zf.buffer() >> (64 - length);
        if (zeros >> (length - 1) != 1 || zeros > count - done) break;
        zf.consume(length);
        lf.consume(length);
        af.consume(length);
        for (uint32_t end = done + static_cast<uint32_t>(zeros); done < end; ++done)
          if (integrate(0, out[done])) overflow();
        last_was_zero = true;
        ++items;
        flip = ~flip;
        continue;
      }
      lf.consume(length);
      af.consume(length);
      const uint64_t negative = (sf.buffer() >> 63) & !zero;
      sf.consume(static_cast<int>(!zero));
      if (integrate(static_cast<int64_t>((amplitude ^ (0 - negative)) + negative), out[done])) overflow();
      last_was_zero = zero;
      ++items;
      flip = ~flip;
      ++done;
    }
    if (done == count) break;

    const uint64_t at = lf.position();
    const uint64_t length = lf.run((items & 1) == 0, 64);
    // Items end at a transition, so only the first item can start with the wrong bit.
    if (length == 0 && at < lf.field_bits()) fail_at(layout.lf_start(), at, "LF", "the first item's bits must be 1");
    if (length == 0)
      fail_at(layout.lf_start(), at, "LF",
              fmt::format("LF ends after {} items, {} of the {} samples the header claims", items, first + done,
                          layout.samples));
    if (length > 64) fail_at(layout.lf_start(), at, "LF", "item longer than 64 bits");
    ++items;
    uint64_t amplitude = 0;
    af.read_wide(static_cast<int>(length), amplitude);  // AF has as many words as LF, so its bits are there

    if (amplitude != 0) {
      if (amplitude >> (length - 1) != 1)
        fail_at(layout.af_start(), at, "AF", fmt::format("{}-bit amplitude {} has a leading 0", length, amplitude));
      uint64_t negative = 0;
      if (!sf.read(1, negative))
        fail_at(layout.sf_start(), sf.position(), "SF", "more non-zero values than SF bits before the ZF");
      if (!negative && amplitude > static_cast<uint64_t>(std::numeric_limits<int64_t>::max()))
        fail_at(layout.af_start(), at, "AF", "amplitude 2^63 is only valid with a negative sign");
      last_was_zero = false;
      if (integrate(negative ? static_cast<int64_t>(0 - amplitude) : static_cast<int64_t>(amplitude), out[done]))
        overflow();
      ++done;
      continue;
    }

    if (last_was_zero)
      fail_at(layout.af_start(), at, "AF", "a zero item follows a zero item: zero runs must be maximal");
    last_was_zero = true;
    if (length == 1) {
      if (integrate(0, out[done])) overflow();
      ++done;
      continue;
    }
    const uint64_t zf_at = zf.position();
    uint64_t zeros = 0;
    if (!zf.read_wide(static_cast<int>(length), zeros))
      fail_at(layout.zf_index, zf_at, "ZF", fmt::format("a {}-bit run length runs past the words given", length));
    if (zeros >> (length - 1) != 1)
      fail_at(layout.zf_index, zf_at, "ZF", fmt::format("{}-bit run length {} has a leading 0", length, zeros));
    if (zeros > layout.samples - (first + done))
      fail_at(layout.zf_index, zf_at, "ZF",
              fmt::format("run of {} zeros at sample {} overruns the {} samples", zeros, first + done,
                          layout.samples));
    run_left = zeros;
  }

  std::copy_n(acc.begin(), N, state.acc.begin());
  state.sample = first + done;
  state.item_bit = lf.position();
  state.sf_bit = sf.position();
  state.zf_bit = zf.position();
  state.items = items;
  state.run_left = run_left;
  state.last_was_zero = last_was_zero;
}

template <std::size_t... Orders>
constexpr auto decoder_table(std::index_sequence<Orders...>) {
  return std::array{&decode_order<static_cast<int>(Orders)>...};
}
constexpr auto kDecoders = decoder_table(std::make_index_sequence<kMaxOrder + 1>{});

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

void decode_samples(const Layout& layout, State& state, int64_t* out, uint32_t count) {
  kDecoders[layout.order](layout, state, out, count);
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
