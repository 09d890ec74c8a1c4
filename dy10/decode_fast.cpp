// ΔY10 fast decoder: a table over item ends and amplitudes, D in short int8 blocks, the reference for the rest.
#include "dy10.h"
#include "image.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>
#include <memory>
#include <utility>

namespace vepro::dy10::detail {
namespace {

// A window is the items that end within the next kWindow LF/AF bits (an item ends where LF changes), up to
// before a third zero run: values, a run, values, a run, values (each part may be empty). One table load per window gives its items' D,
// sign and ZF needs and its length; D is written to an int8 block, which is integrated afterwards in one loop.
constexpr int kWindow = 8;
constexpr int kEntries = 1 << (2 * kWindow);                        // index: kWindow end flags, kWindow AF bits
constexpr uint64_t kEndsMask = ((uint64_t{1} << kWindow) - 1) << kWindow;  // the end flags' place in the index
constexpr int kWindowsPerRefill = 4;    // 4 windows of 8 bits and the end bit after the last fit the 33 of a refill
constexpr uint32_t kMaxPerWindow = 255;  // an 8-bit run (two runs share the 8 bits: fewer)
constexpr uint32_t kBlock = 1024;       // D values decoded before they are integrated
constexpr uint32_t kSlack = 32;         // a window stores up to 16 bytes past its last D value
constexpr uint32_t kFallback = 32;      // samples the reference reads after a window the table does not take
constexpr int kMaxRuns = 2;        // 16 kHz feeds: a run, ±1, ±1, a run in one window
constexpr uint64_t kMaxValue = 127;     // |D| of a 7-bit value: D fits int8
static_assert(kWindowsPerRefill * kWindow + 1 <= 33);

// 16 bytes, so the 2^16 entries take 1 MiB; real data touches few of them.
struct Entry {
  uint64_t magnitudes = 0;  // byte i (memory order): the i-th value's |D| (0 for a lone zero); runs have no byte
  std::array<uint8_t, kMaxRuns> runs{};  // run k: its ZF bits (low nibble, 0: none), the values before it (high)
  uint8_t zf_leads = 0;  // the top 8 ZF bits that must be 1: each run length's leading bit
  uint8_t zf_bits = 0;   // ZF bits of all runs
  uint8_t nonzero = 0;   // bit i: the i-th value is non-zero
  uint8_t counts = 0;    // values (low nibble: values and lone zeros) and signs (high nibble: non-zero values)
  uint8_t flags = 0;     // kOk, kFirstZero, kLastZero; items in the high nibble
  uint8_t bits = 0;      // LF/AF bits of the window's items
};
constexpr uint8_t kOk = 1, kFirstZero = 2, kLastZero = 4;

constexpr int byte_shift(int slot) { return 8 * (std::endian::native == std::endian::little ? slot : 7 - slot); }

// Index: the item-end flags of the window's 8 bits (high byte, the window's first bit as its MSB) and its 8 AF
// bits. Anything the entry cannot say (an item that does not end in the window, a value of more than 7 bits,
// an amplitude with a leading 0, a zero after a zero) leaves kOk clear and goes to the reference, which names
// the errors.
Entry make_entry(int index) {
  Entry e;
  int last_end = -1;
  for (int i = 0; i < kWindow; ++i)
    if (index >> (2 * kWindow - 1 - i) & 1) last_end = i;
  if (last_end < 0) return e;
  bool ok = true, previous_zero = false;
  int values = 0, signs = 0, items = 0, runs = 0, zf_offset = 0;
  for (int start = 0; start <= last_end;) {
    int end = start;
    while (!(index >> (2 * kWindow - 1 - end) & 1)) ++end;
    const int length = end - start + 1;
    uint64_t amplitude = 0;
    for (int i = start; i <= end; ++i) amplitude = amplitude << 1 | static_cast<uint64_t>(index >> (kWindow - 1 - i) & 1);
    const bool zero = amplitude == 0;
    if (zero && length > 1 && runs == kMaxRuns) {
      last_end = start - 1;  // the window ends before a run it cannot hold
      break;
    }
    if ((!zero && length > 7) || (zero && previous_zero) || (!zero && amplitude >> (length - 1) != 1)) ok = false;
    if (items == 0 && zero) e.flags |= kFirstZero;
    ++items;
    previous_zero = zero;
    if (zero && length > 1) {
      {
        e.runs[runs++] = static_cast<uint8_t>(values << 4 | length);
        e.zf_leads |= static_cast<uint8_t>(0x80 >> zf_offset);
        zf_offset += length;
      }
    } else {
      if (length <= 7) e.magnitudes |= amplitude << byte_shift(values);
      if (!zero) {
        e.nonzero |= static_cast<uint8_t>(1 << values);
        ++signs;
      }
      ++values;
    }
    start = end + 1;
  }
  for (int k = runs; k < kMaxRuns; ++k) e.runs[k] = static_cast<uint8_t>(values << 4);  // no run: empty groups
  if (last_end < 0) return Entry{};
  e.bits = static_cast<uint8_t>(last_end + 1);
  e.zf_bits = static_cast<uint8_t>(zf_offset);
  e.counts = static_cast<uint8_t>(signs << 4 | values);
  if (previous_zero) e.flags |= kLastZero;
  if (ok) e.flags |= kOk;
  e.flags |= static_cast<uint8_t>(items << 4);
  return e;
}

const std::array<Entry, kEntries>& entries() {
  static const auto table = [] {
    auto t = std::make_unique<std::array<Entry, kEntries>>();
    for (int index = 0; index < kEntries; ++index) (*t)[index] = make_entry(index);
    return t;
  }();
  return *table;
}

// Sign masks: index = 4 values' non-zero mask << 4 | the next 4 SF bits; byte i is 0xFF when the i-th value is
// negative. (m ^ x) + (m & 1) negates a byte x in 1..127 without a carry into the next byte.
constexpr std::array<uint32_t, 256> make_signs() {
  std::array<uint32_t, 256> table{};
  for (int index = 0; index < 256; ++index) {
    int sign = 3;  // the SF bit for the next non-zero value, MSB first
    for (int slot = 0; slot < 4; ++slot)
      if (index >> (4 + slot) & 1) {
        if (index >> sign & 1) table[index] |= uint32_t{0xFF} << (8 * (std::endian::native == std::endian::little ? slot : 3 - slot));
        --sign;
      }
  }
  return table;
}
constexpr std::array<uint32_t, 256> kSigns = make_signs();

// The byte mask of the negative values among 8: the first 4 values' signs, then the next 4 after theirs.
inline uint64_t negative_mask(uint8_t nonzero, uint64_t sf) {
  const uint32_t low = kSigns[(nonzero & 0xF) << 4 | sf >> 60];
  // Set bits of the low nibble, nibble-wise from a constant: std::popcount is a library call without -mpopcnt.
  const int low_signs = static_cast<int>(0x4332322132212110u >> (4 * (nonzero & 0xF)) & 0xF);
  const uint32_t high = kSigns[(nonzero >> 4) << 4 | (sf << low_signs) >> 60];
  return std::endian::native == std::endian::little ? uint64_t{high} << 32 | low : uint64_t{low} << 32 | high;
}

// The bytes of `values` from slot `slot` (0..8) on, moved to slot 0.
inline uint64_t drop_slots(uint64_t values, int slot) {
  const int half = 4 * slot;  // two shifts: a shift by 64 is undefined
  return std::endian::native == std::endian::little ? values >> half >> half : values << half << half;
}

// `zeros` (0..255) zero bytes at d, 16 of them at least.
inline void store_zeros(int8_t* d, uint64_t zeros) {
  std::memset(d, 0, 16);
  if (zeros > 16) [[unlikely]] std::memset(d + 16, 0, zeros - 16);
}

// MSB-first bit buffer of one field with a refill that does not branch; the unread bits are left-aligned.
struct Field {
  const uint32_t* next;
  const uint32_t* end;
  uint64_t bits = 0;
  int available = 0;

  Field(const uint32_t* begin, const uint32_t* field_end, uint64_t start_bit)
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

// Decodes windows from `state` into block[0..] as D values, stopping before a window the table does not take,
// at LF's last 32 bits, or before a window that does not fit `room`. Returns the D values written; updates
// the bit positions, items and last_was_zero in `state`, not its sample count.
uint32_t decode_block(const Layout& layout, State& state, int8_t* block, uint32_t room) {
  const uint32_t* image = layout.image;
  const uint32_t* lf_begin = image + layout.lf_start();
  const uint32_t* af_begin = image + layout.af_start();
  const uint32_t* sf_begin = image + layout.sf_start();
  const uint32_t* zf_begin = image + layout.zf_index;
  Field lf(lf_begin, af_begin, state.item_bit);
  Field af(af_begin, sf_begin, state.item_bit);  // same bit and length as LF: refilled in step
  Field sf(sf_begin, zf_begin, state.sf_bit);
  Field zf(zf_begin, image + layout.available, state.zf_bit);
  bool last_zero = state.last_was_zero;
  uint64_t items = state.items;
  const std::array<Entry, kEntries>& table = entries();
  int8_t* d = block;
  bool stopped = false;
  while (!stopped) {
    lf.refill();
    af.refill();
    sf.refill();
    zf.refill();
    if (lf.available <= kWindowsPerRefill * kWindow) break;  // LF's last bits: the reference reads them
    for (int window = 0; window < kWindowsPerRefill; ++window) {
      const uint64_t ends = lf.bits ^ (lf.bits << 1);  // bit i set: an item ends at bit i (MSB first)
      const Entry& e = table[(ends >> (64 - 2 * kWindow) & kEndsMask) | af.bits >> (64 - kWindow)];
      const int signs = e.counts >> 4, run0_bits = e.runs[0] & 0xF, run1_bits = e.runs[1] & 0xF;
      // Each run's zeros, 0 without it: its ZF bits as a number (the second run's follow the first's).
      const uint64_t zeros0 = zf.bits >> 1 >> (63 - run0_bits);
      const uint64_t zeros1 = (zf.bits << run0_bits) >> 1 >> (63 - run1_bits);
      // Bitwise, not short-circuit: one well-predicted branch for every case left to the reference, and for
      // a window whose D does not fit `room` (it cannot overrun the samples then: room <= the samples left).
      if (((e.flags & kOk) == 0) | ((e.flags & kFirstZero) != 0 && last_zero) | (signs > sf.available) |
          (e.zf_bits > zf.available) | ((zf.bits >> 56 & e.zf_leads) != e.zf_leads) |
          (static_cast<uint64_t>(d - block) + (e.counts & 0xF) + zeros0 + zeros1 > room)) {
        stopped = true;
        break;
      }
      const int bits = e.bits;
      const uint64_t negative = negative_mask(e.nonzero, sf.bits);
      const uint64_t values = (e.magnitudes ^ negative) + (negative & 0x0101010101010101u);
      // The values stored whole, a run's zeros over what follows the values before it, the values after it
      // moved down to the run's end, and so on: every store is a fixed 8 or 16 bytes (kSlack covers them).
      const int before0 = e.runs[0] >> 4, before1 = e.runs[1] >> 4;
      std::memcpy(d, &values, 8);
      d += before0;
      store_zeros(d, zeros0);
      d += zeros0;
      const uint64_t middle = drop_slots(values, before0);
      std::memcpy(d, &middle, 8);
      d += before1 - before0;
      store_zeros(d, zeros1);
      d += zeros1;
      const uint64_t after = drop_slots(values, before1);
      std::memcpy(d, &after, 8);
      d += (e.counts & 0xF) - before1;
      lf.consume(bits);
      af.consume(bits);
      sf.consume(signs);
      zf.consume(e.zf_bits);
      last_zero = (e.flags & kLastZero) != 0;
      items += e.flags >> 4;
    }
  }
  state.item_bit = lf.position(lf_begin);
  state.sf_bit = sf.position(sf_begin);
  state.zf_bit = zf.position(zf_begin);
  state.items = items;
  state.last_was_zero = last_zero;
  return static_cast<uint32_t>(d - block);
}

// D (|D| <= 15) through the n accumulators into y. With every |acc[j]| and |D| at most M, t steps leave
// |acc[j]| <= M (t+1)^(n-j), so when M (size+1)^n < 2^63 no add can overflow and the loop runs without tests;
// otherwise it returns false and changes nothing (the reference then integrates with a test per add).
template <int N>
bool integrate_block(State& state, const int8_t* d, uint32_t size, int64_t* y) {
  if constexpr (N == 0) {
    std::copy_n(d, size, y);
  } else {
    std::array<int64_t, N> acc;
    std::copy_n(state.acc.begin(), N, acc.begin());
    uint64_t largest = kMaxValue;
    for (int64_t a : acc) largest = std::max(largest, a < 0 ? 0 - static_cast<uint64_t>(a) : static_cast<uint64_t>(a));
    if (std::bit_width(largest) + N * std::bit_width(size + 1u) > 63) return false;
    for (uint32_t i = 0; i < size; ++i) {
      acc[N - 1] += d[i];
      for (int j = N - 2; j >= 0; --j) acc[j] += acc[j + 1];
      y[i] = acc[0];
    }
    std::copy_n(acc.begin(), N, state.acc.begin());
  }
  state.sample += size;
  return true;
}

template <int N>
void decode_order(const Layout& layout, State& state, int64_t* out, uint32_t count) {
  int8_t block[kBlock + kSlack];
  uint32_t done = 0;
  while (done < count) {
    const uint32_t left = count - done;
    // The ICs, the image's first item (whose LF bits must be 1s) and the rest of a zero run: the reference.
    if (state.sample < static_cast<uint32_t>(N) || state.items == 0 || state.run_left > 0) {
      uint32_t take = 1;
      if (state.sample < static_cast<uint32_t>(N)) take = static_cast<uint32_t>(N) - state.sample;
      if (state.run_left > 0) take = static_cast<uint32_t>(std::min<uint64_t>(state.run_left, left));
      take = std::min(take, left);
      reference_decode_samples(layout, state, out + done, take);
      done += take;
      continue;
    }
    const uint32_t room = std::min(kBlock, left);
    const State before = state;
    const uint32_t filled = decode_block(layout, state, block, room);
    if (filled > 0 && !integrate_block<N>(state, block, filled, out + done)) {
      state = before;  // the overflow bound does not hold: the reference reads the same items with its tests
      reference_decode_samples(layout, state, out + done, filled);
    }
    done += filled;
    if (room == kBlock && filled > kBlock - kMaxPerWindow) continue;  // the block is full, nothing stalled
    // A window the table does not take, LF's last bits, or the last samples of the call.
    const uint32_t take = std::min(kFallback, count - done);
    reference_decode_samples(layout, state, out + done, take);
    done += take;
  }
}

template <std::size_t... Orders>
constexpr auto decoder_table(std::index_sequence<Orders...>) {
  return std::array{&decode_order<static_cast<int>(Orders)>...};
}
constexpr auto kDecoders = decoder_table(std::make_index_sequence<kMaxOrder + 1>{});

}  // namespace

void decode_samples(const Layout& layout, State& state, int64_t* out, uint32_t count) {
  kDecoders[layout.order](layout, state, out, count);
}

}  // namespace vepro::dy10::detail
