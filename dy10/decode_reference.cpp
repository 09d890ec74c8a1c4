// ΔY10 reference decoder: the scalar decoder (4-bit window table and item-by-item general path) every faster
// decoder is compared against, and the fallback that reads what they do not take and names every error.
#include "bits.h"
#include "dy10.h"
#include "image.h"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>
#include <string_view>
#include <utility>

namespace vepro::dy10 {
namespace detail {
namespace {

// The fast path reads the items in windows of kWindow LF/AF bits through a table: all complete items of the
// window that are non-zero values or lone zeros, and at most one zero run, which ends the window. Values of
// at most kWindow bits fit int8, so D goes into an int8 block that the accumulators then read in one loop.
constexpr int kWindow = 4;
constexpr int kLookupsPerRefill = 8;  // 8 windows of 4 bits and the bit after the last fit the 33 of a refill
constexpr uint32_t kMaxPerWindow = (1u << kWindow) - 1;  // a run of 4 ZF bits
constexpr uint32_t kZeroStore = 16;  // zeros stored after a window's values: >= kMaxPerWindow, one 16-byte store
constexpr uint32_t kBlock = 1024;    // D values decoded before they are integrated
static_assert(kLookupsPerRefill * kWindow + 1 <= 33);

// What a window holds. The index is the 4 LF bits after the window's first bit (LF XORed with its first bit,
// so that the first item's bits are 0s; the 4th bit is the one after the window, needed to see where an
// item of the window ends) and the window's 4 AF bits.
struct WindowEntry {
  uint32_t magnitudes = 0;  // byte i (in memory order) is the i-th value's |D|, 0 for a lone zero
  uint8_t values = 0;       // values and lone zeros
  uint8_t bits = 0;         // LF/AF bits used, the run's included; 0: the first item is not for the fast path
  uint8_t run_bits = 0;     // the run's LF/AF bits (= its ZF bits), 0 when there is no run
  uint8_t signs = 0;        // non-zero values: SF bits used
  uint8_t nonzero = 0;      // bit i: the i-th value is non-zero
  uint8_t items = 0;        // values, lone zeros and the run
  bool first_zero = false;  // the first item is a zero (a zero after a zero is refused)
  bool last_zero = false;
};

constexpr int byte_shift(int slot) { return 8 * (std::endian::native == std::endian::little ? slot : 3 - slot); }

constexpr std::array<WindowEntry, 256> make_window_table() {
  std::array<WindowEntry, 256> table{};
  for (int index = 0; index < 256; ++index) {
    // lf[0] is the window's first LF bit (0 after the XOR), lf[4] the bit after the window.
    int lf[kWindow + 1] = {0, index >> 7 & 1, index >> 6 & 1, index >> 5 & 1, index >> 4 & 1};
    int af[kWindow] = {index >> 3 & 1, index >> 2 & 1, index >> 1 & 1, index & 1};
    WindowEntry& e = table[index];
    int pos = 0;
    bool previous_zero = false;
    while (pos < kWindow) {
      int length = 1;
      while (pos + length < kWindow + 1 && lf[pos + length] == lf[pos]) ++length;
      if (pos + length > kWindow) break;  // the item does not end inside the window
      uint32_t amplitude = 0;
      for (int i = 0; i < length; ++i) amplitude = amplitude << 1 | static_cast<uint32_t>(af[pos + i]);
      const bool zero = amplitude == 0;
      if (!zero && amplitude >> (length - 1) != 1) break;  // a leading 0: the general path names it
      if (zero && previous_zero) break;
      if (e.items == 0) e.first_zero = zero;
      ++e.items;
      pos += length;
      e.last_zero = previous_zero = zero;
      if (zero && length > 1) {
        e.run_bits = static_cast<uint8_t>(length);
        break;
      }
      e.magnitudes |= amplitude << byte_shift(e.values);
      if (!zero) {
        e.nonzero |= static_cast<uint8_t>(1 << e.values);
        ++e.signs;
      }
      ++e.values;
    }
    e.bits = static_cast<uint8_t>(pos);
  }
  return table;
}
constexpr std::array<WindowEntry, 256> kWindows = make_window_table();

// Sign masks: index = the window's non-zero mask << 4 | the next 4 SF bits; byte i is 0xFF when the i-th value
// is negative. (m ^ x) + (m & 1) negates a byte x in 1..15 without a carry into the next byte.
constexpr std::array<uint32_t, 256> make_sign_table() {
  std::array<uint32_t, 256> table{};
  for (int index = 0; index < 256; ++index) {
    int sign = 3;  // the SF bit for the next non-zero value, MSB first
    for (int slot = 0; slot < kWindow; ++slot)
      if (index >> (4 + slot) & 1) {
        if (index >> sign & 1) table[index] |= uint32_t{0xFF} << byte_shift(slot);
        --sign;
      }
  }
  return table;
}
constexpr std::array<uint32_t, 256> kSigns = make_sign_table();

// MSB-first bit buffer of one field with a refill that does not branch; the unread bits are left-aligned.
struct FastField {
  const uint32_t* next;
  const uint32_t* end;
  uint64_t bits = 0;
  int available = 0;

  FastField(const uint32_t* begin, const uint32_t* field_end, uint64_t start_bit)
      : next(begin + start_bit / 32), end(field_end) {
    refill();
    bits <<= start_bit % 32;
    available -= static_cast<int>(start_bit % 32);
  }
  // Adds the next word when at most 32 bits are left and the field has one. The load is always from the
  // image (end - 1 is at least its word 2), so it needs no branch.
  void refill() {
    const bool load = (available <= 32) & (next < end);
    const uint32_t word = *(next < end ? next : end - 1);
    bits |= ((static_cast<uint64_t>(word) << 32) >> (available & 63)) & (0 - static_cast<uint64_t>(load));
    next += load;
    available += load ? 32 : 0;
  }
  void consume(int count) {
    bits <<= count;
    available -= count;
  }
  uint64_t position(const uint32_t* begin) const { return static_cast<uint64_t>(next - begin) * 32 - available; }
};

// Decodes items from `state` into block[0..] as D values, stopping before a window the fast path does not
// take (the general path then reads it and names any error) or when the next window might not fit `room`.
// Returns the number of D values written; updates the bit positions, items and last_was_zero in `state`,
// not its sample count.
uint32_t decode_items_fast(const Layout& layout, State& state, int8_t* block, uint32_t room) {
  const uint32_t* image = layout.image;
  const uint32_t* lf_begin = image + layout.lf_start();
  const uint32_t* af_begin = image + layout.af_start();
  const uint32_t* sf_begin = image + layout.sf_start();
  const uint32_t* zf_begin = image + layout.zf_index;
  FastField lf(lf_begin, af_begin, state.item_bit);
  FastField af(af_begin, sf_begin, state.item_bit);  // same bit and length as LF: refilled in step
  FastField sf(sf_begin, zf_begin, state.sf_bit);
  FastField zf(zf_begin, image + layout.available, state.zf_bit);
  bool last_zero = state.last_was_zero;
  uint64_t items = state.items;
  int8_t* d = block;

  bool stalled = false;
  while (!stalled && static_cast<uint32_t>(d - block) + kMaxPerWindow <= room) {
    lf.refill();
    af.refill();
    sf.refill();
    zf.refill();
    if (lf.available <= kLookupsPerRefill * kWindow) break;  // LF's last bits: the general path reads them
    const uint32_t room_left = room - static_cast<uint32_t>(d - block);
    const uint32_t lookups = std::min<uint32_t>(kLookupsPerRefill, room_left / kMaxPerWindow);
    for (uint32_t lookup = 0; lookup < lookups; ++lookup) {
      const uint64_t same = lf.bits ^ static_cast<uint64_t>(static_cast<int64_t>(lf.bits) >> 63);
      const WindowEntry& e = kWindows[(same >> 59 & 0xF) << 4 | af.bits >> 60];
      const int run_bits = e.run_bits;
      const uint32_t zeros = static_cast<uint32_t>(zf.bits >> 1 >> (63 - run_bits));  // 0 without a run
      // Bitwise, not short-circuit: one well-predicted branch for every case left to the general path.
      if ((e.bits == 0) | (e.first_zero & last_zero) | (e.signs > sf.available) |
          ((run_bits != 0) & ((run_bits > zf.available) | !(zf.bits >> 63)))) {
        stalled = true;
        break;
      }
      const uint32_t negative = kSigns[e.nonzero << 4 | sf.bits >> 60];
      const uint32_t values = (e.magnitudes ^ negative) + (negative & 0x01010101u);
      std::memcpy(d, &values, 4);
      std::memset(d + e.values, 0, kZeroStore);  // the run's zeros, if any
      d += e.values + zeros;
      lf.consume(e.bits);
      af.consume(e.bits);
      sf.consume(e.signs);
      zf.consume(run_bits);
      last_zero = e.last_zero;
      items += e.items;
    }
  }
  state.item_bit = lf.position(lf_begin);
  state.sf_bit = sf.position(sf_begin);
  state.zf_bit = zf.position(zf_begin);
  state.items = items;
  state.last_was_zero = last_zero;
  return static_cast<uint32_t>(d - block);
}

// The decoder proper, with the order fixed at compile time so the accumulator cascade unrolls into registers.
template <int N>
void decode_order(const Layout& layout, State& state, int64_t* out, uint32_t count) {
  std::array<int64_t, N> acc;
  std::copy_n(state.acc.begin(), N, acc.begin());
  uint32_t done = 0;
  const uint32_t first = state.sample;  // sample first + done comes next

  auto overflow = [&](uint32_t offset) {
    throw Error(fmt::format("sample {}: the value overflows the 64-bit accumulators", first + done + offset));
  };

  // Samples 0..n-1 come from the ICs: IC[k] enters at level k and cascades down.
  for (; done < count && first + done < static_cast<uint32_t>(N); ++done) {
    const int k = static_cast<int>(first + done);
    acc[k] = layout.ic[k];
    for (int j = k - 1; j >= 0; --j)
      if (__builtin_add_overflow(acc[j], acc[j + 1], &acc[j])) overflow(0);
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

  // A block of the fast path's D (|D| <= kMaxPerWindow) into out[done..]. With every |acc[j]| and |D| at most
  // M, t steps leave |acc[j]| <= M (t+1)^(n-j), so when M (size+1)^n < 2^63 no add can overflow and the loop
  // runs without tests; otherwise each sample is checked.
  auto integrate_block = [&](const int8_t* d, uint32_t size) {
    int64_t* y = out + done;
    if constexpr (N == 0) {
      std::copy_n(d, size, y);
    } else {
      uint64_t largest = kMaxPerWindow;
      for (int64_t a : acc)
        largest = std::max(largest, a < 0 ? 0 - static_cast<uint64_t>(a) : static_cast<uint64_t>(a));
      if (std::bit_width(largest) + N * std::bit_width(size + 1u) <= 63) {
        for (uint32_t i = 0; i < size; ++i) {
          acc[N - 1] += d[i];
          for (int j = N - 2; j >= 0; --j) acc[j] += acc[j + 1];
          y[i] = acc[0];
        }
      } else {
        for (uint32_t i = 0; i < size; ++i)
          if (integrate(d[i], y[i])) overflow(i);
      }
    }
    done += size;
  };

  int8_t block[kBlock + kZeroStore];  // a window stores zeros past its values
  // After a stall the general path takes this many items before the fast path is tried again, so that data
  // the fast path cannot take (long items) does not pay for both.
  constexpr int kGeneralStretch = 8;

  while (done < count) {
    if (state.run_left > 0) {
      const uint32_t zeros = static_cast<uint32_t>(std::min<uint64_t>(state.run_left, count - done));
      for (uint32_t i = 0; i < zeros; ++i)
        if (integrate(0, out[done + i])) overflow(i);
      done += zeros;
      state.run_left -= zeros;
      continue;
    }

    if (state.items > 0) {
      const uint32_t room = std::min(kBlock, count - done);
      const uint32_t filled = decode_items_fast(layout, state, block, room);
      integrate_block(block, filled);
      if (done == count) break;
      if (filled + kMaxPerWindow > room && room == kBlock) continue;  // the block was full, not stalled
    }

    // The general path: any item, one at a time, every check with its message.
    const uint32_t* image = layout.image;
    BitReader lf(image + layout.lf_start(), image + layout.af_start(), state.item_bit);
    BitReader af(image + layout.af_start(), image + layout.sf_start(), state.item_bit);
    BitReader sf(image + layout.sf_start(), image + layout.zf_index, state.sf_bit);
    BitReader zf(image + layout.zf_index, image + layout.available, state.zf_bit);
    for (int stretch = 0; stretch < kGeneralStretch && done < count && state.run_left == 0; ++stretch) {
      const uint64_t at = lf.position();
      const uint64_t length = lf.run((state.items & 1) == 0, 64);
      // Items end at a transition, so only the first item can start with the wrong bit.
      if (length == 0 && at < lf.field_bits())
        fail_at(layout.lf_start(), at, "LF", "the first item's bits must be 1");
      if (length == 0)
        fail_at(layout.lf_start(), at, "LF",
                fmt::format("LF ends after {} items, {} of the {} samples the header claims", state.items,
                            first + done, layout.samples));
      if (length > 64) fail_at(layout.lf_start(), at, "LF", "item longer than 64 bits");
      ++state.items;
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
        state.last_was_zero = false;
        if (integrate(negative ? static_cast<int64_t>(0 - amplitude) : static_cast<int64_t>(amplitude), out[done]))
          overflow(0);
        ++done;
        continue;
      }

      if (state.last_was_zero)
        fail_at(layout.af_start(), at, "AF", "a zero item follows a zero item: zero runs must be maximal");
      state.last_was_zero = true;
      if (length == 1) {
        if (integrate(0, out[done])) overflow(0);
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
      state.run_left = zeros;
    }
    state.item_bit = lf.position();
    state.sf_bit = sf.position();
    state.zf_bit = zf.position();
  }

  std::copy_n(acc.begin(), N, state.acc.begin());
  state.sample = first + done;
}

template <std::size_t... Orders>
constexpr auto decoder_table(std::index_sequence<Orders...>) {
  return std::array{&decode_order<static_cast<int>(Orders)>...};
}
constexpr auto kDecoders = decoder_table(std::make_index_sequence<kMaxOrder + 1>{});
}  // namespace

void reference_decode_samples(const Layout& layout, State& state, int64_t* out, uint32_t count) {
  kDecoders[layout.order](layout, state, out, count);
}

}  // namespace detail
}  // namespace vepro::dy10
