// ΔY10 encoder: backward differences of the samples, then the LF/AF/SF/ZF fields packed into one image.
#include "bits.h"
#include "dy10.h"

#include <fmt/format.h>

#include <bit>
#include <limits>

namespace vepro::dy10 {
namespace {

using detail::BitWriter;

uint64_t magnitude(int64_t d) { return d < 0 ? 0 - static_cast<uint64_t>(d) : static_cast<uint64_t>(d); }
int bit_width(uint64_t v) { return static_cast<int>(std::bit_width(v)); }
uint64_t words_for(uint64_t bits) { return (bits + 31) / 32; }
bool fits_int32(int64_t v) {
  return v >= std::numeric_limits<int32_t>::min() && v <= std::numeric_limits<int32_t>::max();
}

void check_length(std::size_t length) {
  if (length > kMaxSamples)
    throw Error(fmt::format("{} samples do not fit one image (at most 2^28-1 = {})", length, kMaxSamples));
}
void check_order(int order) {
  if (order < 0 || order > kMaxOrder) throw Error(fmt::format("order {} is outside 0..{}", order, kMaxOrder));
}

// Groups D values into the format's items: non-zero values, lone zeros and maximal runs of >= 2 zeros.
template <class Sink>
struct Itemizer {
  Sink sink;
  uint64_t zeros = 0;

  void push(int64_t d) {
    if (d == 0) {
      ++zeros;
      return;
    }
    flush();
    sink.value(d);
  }
  void flush() {
    if (zeros == 1) sink.lone_zero();
    if (zeros >= 2) sink.zero_run(zeros);
    zeros = 0;
  }
};

// Counts field bits only: what image_words_by_order needs for every order at once.
struct SizeSink {
  uint64_t lf_bits = 0, sf_bits = 0, zf_bits = 0;
  void value(int64_t d) {
    lf_bits += bit_width(magnitude(d));
    ++sf_bits;
  }
  void lone_zero() { ++lf_bits; }
  void zero_run(uint64_t count) {
    const int k = bit_width(count);
    lf_bits += k;
    zf_bits += k;
  }
  uint64_t image_words(int order) const {
    return kHeaderWords + order + 2 * words_for(lf_bits) + words_for(sf_bits) + words_for(zf_bits);
  }
};

// Writes the four fields; LF items alternate 1s and 0s, starting with 1s.
struct FieldSink {
  BitWriter lf, af, sf, zf;
  bool lf_bit = true;

  void item(uint64_t amplitude, int length) {
    lf.repeat(lf_bit, length);
    af.put_wide(amplitude, length);
    lf_bit = !lf_bit;
  }
  void value(int64_t d) {
    const uint64_t m = magnitude(d);
    item(m, bit_width(m));
    sf.put(d < 0, 1);
  }
  void lone_zero() { item(0, 1); }
  void zero_run(uint64_t count) {
    const int k = bit_width(count);
    item(0, k);
    zf.put(count, k);
  }
};

// Walks the difference table one sample at a time: level[j] holds (∇^j y)[k] for j <= min(k, top).
struct Differencer {
  int top;
  std::array<int64_t, kMaxOrder + 1> level{};

  // Computes levels 0..min(k, top) for sample k; returns the first level that overflows, or -1.
  int step(uint64_t k, int64_t y) {
    const int highest = k < static_cast<uint64_t>(top) ? static_cast<int>(k) : top;
    int64_t below = y;
    for (int j = 0; j < highest; ++j) {
      int64_t next;
      const bool overflowed = __builtin_sub_overflow(below, level[j], &next);
      level[j] = below;  // levels up to j stay valid for the lower orders
      if (overflowed) return j + 1;
      below = next;
    }
    level[highest] = below;
    return -1;
  }
};

[[noreturn]] void overflow(int order, uint64_t k) {
  throw Error(fmt::format("order {}: the difference at sample {} overflows int64", order, k));
}

}  // namespace

std::vector<int64_t> differences(std::span<const int64_t> samples, int order) {
  check_order(order);
  std::vector<int64_t> d;
  if (samples.size() > static_cast<std::size_t>(order)) d.reserve(samples.size() - order);
  Differencer diff{order};
  for (uint64_t k = 0; k < samples.size(); ++k) {
    if (diff.step(k, samples[k]) >= 0) overflow(order, k);
    if (k >= static_cast<uint64_t>(order)) d.push_back(diff.level[order]);
  }
  return d;
}

std::vector<uint32_t> encode(std::span<const int64_t> samples, int order) {
  check_order(order);
  check_length(samples.size());
  std::vector<uint32_t> lf, af, sf, zf;
  lf.reserve(samples.size() / 8 + 1);
  af.reserve(samples.size() / 8 + 1);
  Itemizer<FieldSink> items{FieldSink{BitWriter(lf), BitWriter(af), BitWriter(sf), BitWriter(zf)}};
  std::vector<uint32_t> image(kHeaderWords + order, 0);

  Differencer diff{order};
  for (uint64_t k = 0; k < samples.size(); ++k) {
    if (diff.step(k, samples[k]) >= 0) overflow(order, k);
    if (k < static_cast<uint64_t>(order)) {
      const int64_t ic = diff.level[k];
      if (!fits_int32(ic))
        throw Error(fmt::format("order {}: IC[{}] = {} does not fit int32", order, k, ic));
      image[kHeaderWords + k] = static_cast<uint32_t>(ic);
    } else {
      items.push(diff.level[order]);
    }
  }
  items.flush();

  FieldSink& f = items.sink;
  // LF pads with the complement of its last bit, which is the bit the next item would use.
  f.lf.finish(f.lf_bit);
  f.af.finish(false);
  f.sf.finish(false);
  f.zf.finish(false);

  image[0] = static_cast<uint32_t>(order) << 28 | static_cast<uint32_t>(samples.size());
  image[1] = static_cast<uint32_t>(lf.size());
  image[2] = static_cast<uint32_t>(kHeaderWords + order + lf.size() + af.size() + sf.size());
  image.reserve(image[2] + zf.size());
  image.insert(image.end(), lf.begin(), lf.end());
  image.insert(image.end(), af.begin(), af.end());
  image.insert(image.end(), sf.begin(), sf.end());
  image.insert(image.end(), zf.begin(), zf.end());
  return image;
}

std::array<std::optional<uint64_t>, kMaxOrder + 1> image_words_by_order(std::span<const int64_t> samples) {
  std::array<std::optional<uint64_t>, kMaxOrder + 1> words{};
  if (samples.size() > kMaxSamples) return words;

  std::array<Itemizer<SizeSink>, kMaxOrder + 1> items{};
  int valid_orders = kMaxOrder + 1;  // orders >= this are refused
  Differencer diff{kMaxOrder};
  for (uint64_t k = 0; k < samples.size(); ++k) {
    diff.top = valid_orders - 1;
    const int overflowed = diff.step(k, samples[k]);
    if (overflowed >= 0) valid_orders = overflowed;
    // An IC that misses int32 refuses every order that stores it.
    if (k < static_cast<uint64_t>(valid_orders) && !fits_int32(diff.level[k])) valid_orders = static_cast<int>(k) + 1;
    const int highest = k < static_cast<uint64_t>(valid_orders - 1) ? static_cast<int>(k) : valid_orders - 1;
    for (int n = 0; n <= highest; ++n) items[n].push(diff.level[n]);
  }
  for (int n = 0; n < valid_orders; ++n) {
    items[n].flush();
    words[n] = items[n].sink.image_words(n);
  }
  return words;
}

std::vector<uint32_t> encode_auto(std::span<const int64_t> samples) {
  check_length(samples.size());
  const auto words = image_words_by_order(samples);
  int best = 0;  // order 0 is always possible: no ICs, D = y
  for (int n = 1; n <= kMaxOrder; ++n)
    if (words[n] && *words[n] < *words[best]) best = n;
  return encode(samples, best);
}

}  // namespace vepro::dy10
