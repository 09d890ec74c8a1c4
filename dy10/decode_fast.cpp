// ΔY10 fast decoder: a table over item ends and amplitudes, D in short int8 blocks, the reference for the rest.
#include "dy10.h"
#include "image.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>
#include <utility>
#ifdef DY10_DEBUG
#include <cstdio>
#endif

namespace vepro::dy10::detail {
namespace {

// A window is the items that end within the next kWindow LF/AF bits. Where they end follows from LF alone
// (an item ends where LF changes), so the next window's start is a count of trailing zeros away and does not
// wait for the table load; the table then says what the items are. Four bits hold at most one zero run
// (a run takes >= 2 bits and never follows a zero), so a window is values, a run, values.
constexpr int kWindow = 4;
constexpr int kWindowsPerRefill = 8;  // 8 windows of 4 bits and the end bit after the last fit the 33 of a refill
constexpr uint32_t kMaxPerWindow = 15;  // a 4-bit run; a 2-bit run and 2 values give 5, 4 values 4
constexpr uint32_t kBlock = 1024;       // D values decoded before they are integrated
constexpr uint32_t kSlack = 32;         // a window stores up to 20 bytes past its first value
constexpr uint32_t kFallback = 32;      // samples the reference reads after a window the table does not take
static_assert(kWindowsPerRefill * kWindow + 1 <= 33);

struct Entry {
  uint32_t magnitudes = 0;  // byte i (memory order): the i-th value's |D| (0 for a lone zero); the run has no byte
  uint8_t ok = 0;           // every item ends here, has at most 4 bits, is canonical, no zero follows a zero
  uint8_t bits = 0;         // LF/AF bits of the window's items
  uint8_t values = 0;       // values and lone zeros
  uint8_t before_run = 0;   // values before the run (all of them without a run)
  uint8_t run_bits = 0;     // the run's LF/AF bits (= its ZF bits), 0 without a run
  uint8_t signs = 0;        // non-zero values: SF bits used
  uint8_t nonzero = 0;      // bit i: the i-th value is non-zero
  uint8_t items = 0;        // values, lone zeros and the run
  uint8_t first_zero = 0;   // the first item is a zero (a zero after a zero is refused)
  uint8_t last_zero = 0;
};

constexpr int byte_shift(int slot) { return 8 * (std::endian::native == std::endian::little ? slot : 3 - slot); }

// Index: the item-end flags of the window's 4 bits (high nibble, the window's first bit as its MSB) and its 4 AF
// bits. Anything the entry cannot say (an item that does not end in the window, more than 4 bits, an amplitude
// with a leading 0, a zero after a zero) leaves ok = 0 and goes to the reference, which names the errors.
constexpr std::array<Entry, 256> make_entries() {
  std::array<Entry, 256> table{};
  for (int index = 0; index < 256; ++index) {
    Entry& e = table[index];
    int last_end = -1;
    for (int i = 0; i < kWindow; ++i)
      if (index >> (7 - i) & 1) last_end = i;
    if (last_end < 0) continue;
    bool ok = true, previous_zero = false;
    for (int start = 0; start <= last_end;) {
      int end = start;
      while (!(index >> (7 - end) & 1)) ++end;
      const int length = end - start + 1;
      uint32_t amplitude = 0;
      for (int i = start; i <= end; ++i) amplitude = amplitude << 1 | static_cast<uint32_t>(index >> (3 - i) & 1);
      const bool zero = amplitude == 0;
      if ((zero && previous_zero) || (!zero && amplitude >> (length - 1) != 1)) ok = false;
      if (e.items == 0) e.first_zero = zero;
      ++e.items;
      e.last_zero = previous_zero = zero;
      if (zero && length > 1) {
        e.run_bits = static_cast<uint8_t>(length);
        e.before_run = e.values;
      } else {
        e.magnitudes |= amplitude << byte_shift(e.values);
        if (!zero) {
          e.nonzero |= static_cast<uint8_t>(1 << e.values);
          ++e.signs;
        }
        ++e.values;
      }
      start = end + 1;
    }
    if (e.run_bits == 0) e.before_run = e.values;
    e.bits = static_cast<uint8_t>(last_end + 1);
    e.ok = ok;
  }
  return table;
}
constexpr std::array<Entry, 256> kEntries = make_entries();

// Sign masks: index = the window's non-zero mask << 4 | the next 4 SF bits; byte i is 0xFF when the i-th value
// is negative. (m ^ x) + (m & 1) negates a byte x in 1..15 without a carry into the next byte.
constexpr std::array<uint32_t, 256> make_signs() {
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
constexpr std::array<uint32_t, 256> kSigns = make_signs();

// The bytes of `values` from slot `slot` on, moved to slot 0.
inline uint32_t drop_slots(uint32_t values, int slot) {
  const uint64_t wide = values;
  return static_cast<uint32_t>(std::endian::native == std::endian::little ? wide >> (8 * slot) : wide << (8 * slot));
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
// at LF's last 32 bits, or when the next window might not fit `room`. Returns the D values written; updates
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
  int8_t* d = block;
  // A window may start at or before block + last_start, so that its up to kMaxPerWindow values fit `room`.
  const uint32_t last_start = room >= kMaxPerWindow ? room - kMaxPerWindow : 0;
  auto fits = [&] { return static_cast<uint32_t>(d - block) <= last_start; };

  bool stalled = room < kMaxPerWindow;
  while (!stalled && fits()) {
    lf.refill();
    af.refill();
    sf.refill();
    zf.refill();
    if (lf.available <= kWindowsPerRefill * kWindow) break;  // LF's last bits: the reference reads them
    for (int window = 0; window < kWindowsPerRefill && fits(); ++window) {
      const uint64_t ends = lf.bits ^ (lf.bits << 1);  // bit i set: an item ends at bit i (MSB first)
      const Entry& e = kEntries[(ends >> 56 & 0xF0) | af.bits >> 60];
      const int run_bits = e.run_bits;
      // Bitwise, not short-circuit: one well-predicted branch for every case left to the reference.
      if ((e.ok == 0) | (e.first_zero & last_zero) | (e.signs > sf.available) |
          ((run_bits != 0) & ((run_bits > zf.available) | !(zf.bits >> 63)))) {
        stalled = true;
        break;
      }
      // The window's length from the ends alone: up to its last end (bit 4 keeps the count defined without one).
      const int bits = kWindow - std::countr_zero(static_cast<uint32_t>(ends >> 60) | 0x10u);
      const uint32_t zeros = static_cast<uint32_t>(zf.bits >> 1 >> (63 - run_bits));  // 0 without a run
      const uint32_t negative = kSigns[e.nonzero << 4 | sf.bits >> 60];
      const uint32_t values = (e.magnitudes ^ negative) + (negative & 0x01010101u);
      std::memcpy(d, &values, 4);
      std::memset(d + e.before_run, 0, 16);  // the run's zeros, if any
      int8_t* after = d + e.before_run + zeros;
      const uint32_t rest = drop_slots(values, e.before_run);
      std::memcpy(after, &rest, 4);
      d = after + (e.values - e.before_run);
      lf.consume(bits);
      af.consume(bits);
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
    uint64_t largest = kMaxPerWindow;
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
#ifdef DY10_DEBUG
    fprintf(stderr, "block: room %u filled %u item_bit %lu items %lu\n", room, filled, state.item_bit, state.items);
#endif
    if (filled > 0 && !integrate_block<N>(state, block, filled, out + done)) {
      state = before;  // the overflow bound does not hold: the reference reads the same items with its tests
      reference_decode_samples(layout, state, out + done, filled);
    }
    done += filled;
    if (room == kBlock && room - filled < kMaxPerWindow) continue;  // the block is full, nothing stalled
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
