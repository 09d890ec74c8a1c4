// Word-wide MSB-first bit buffers over 32-bit words, the building blocks of the ΔY10 fields.
#pragma once

#include <bit>
#include <cstdint>
#include <vector>

namespace vepro::dy10::detail {

// Appends bit strings most-significant bit first; a 64-bit accumulator is flushed 32 bits at a time.
class BitWriter {
 public:
  explicit BitWriter(std::vector<uint32_t>& out) : out_(out) {}

  // The low `count` bits of `value`, count in 0..32.
  void put(uint64_t value, int count) {
    acc_ = (acc_ << count) | (value & low_mask(count));
    pending_ += count;
    bits_ += count;
    if (pending_ >= 32) {
      pending_ -= 32;
      out_.push_back(static_cast<uint32_t>(acc_ >> pending_));
    }
  }

  // Up to 64 bits.
  void put_wide(uint64_t value, int count) {
    if (count > 32) {
      put(value >> 32, count - 32);
      count = 32;
    }
    put(value, count);
  }

  // `count` copies of `bit` (any count).
  void repeat(bool bit, uint64_t count) {
    const uint64_t pattern = bit ? ~uint64_t{0} : 0;
    for (; count >= 32; count -= 32) put(pattern, 32);
    put(pattern, static_cast<int>(count));
  }

  // Pads the last word with `pad` bits so the next field starts on a fresh word.
  void finish(bool pad) {
    if (pending_ > 0) put(pad ? ~uint64_t{0} : 0, 32 - pending_);
  }

  uint64_t bits() const { return bits_; }  // including padding written by finish()

 private:
  static uint64_t low_mask(int count) { return count >= 64 ? ~uint64_t{0} : (uint64_t{1} << count) - 1; }

  std::vector<uint32_t>& out_;
  uint64_t acc_ = 0;
  int pending_ = 0;  // bits in acc_ not yet flushed
  uint64_t bits_ = 0;
};

// Reads a field of `words` MSB-first; `buf_` holds `avail_` unread bits left-aligned, the rest are zero.
class BitReader {
 public:
  BitReader(const uint32_t* begin, const uint32_t* end, uint64_t start_bit) : begin_(begin), next_(begin), end_(end) {
    const uint64_t word = start_bit / 32;
    next_ = begin + (word < static_cast<uint64_t>(end - begin) ? word : end - begin);
    refill();
    skip_within(static_cast<int>(start_bit % 32));
  }

  uint64_t position() const { return static_cast<uint64_t>(next_ - begin_) * 32 - avail_; }
  uint64_t field_bits() const { return static_cast<uint64_t>(end_ - begin_) * 32; }

  // Reads `count` (0..32) bits; returns false when the field holds fewer.
  bool read(int count, uint64_t& value) {
    refill();
    if (avail_ < count) return false;
    value = count == 0 ? 0 : buf_ >> (64 - count);
    consume(count);
    return true;
  }

  // Reads `count` (0..64) bits.
  bool read_wide(int count, uint64_t& value) {
    if (count <= 32) return read(count, value);
    uint64_t high = 0, low = 0;
    if (!read(count - 32, high) || !read(32, low)) return false;
    value = high << 32 | low;
    return true;
  }

  // Consumes the run of bits equal to `bit` starting here and returns its length; stops counting past `limit`
  // (the caller refuses such items) and at the end of the field.
  uint64_t run(bool bit, uint64_t limit) {
    const uint64_t flip = bit ? ~uint64_t{0} : 0;
    uint64_t length = 0;
    for (;;) {
      refill();
      if (avail_ == 0) return length;
      const uint64_t x = buf_ ^ flip;
      int r = x == 0 ? 64 : std::countl_zero(x);
      if (r > avail_) r = avail_;
      const bool transition = r < avail_;
      consume(r);
      length += r;
      if (transition || length > limit) return length;
    }
  }

 private:
  // After refill() at least 33 bits are buffered unless the field ends sooner.
  void refill() {
    if (avail_ <= 32 && next_ < end_) {
      buf_ |= static_cast<uint64_t>(*next_++) << (32 - avail_);
      avail_ += 32;
    }
  }
  void consume(int count) {
    buf_ = count >= 64 ? 0 : buf_ << count;
    avail_ -= count;
  }
  void skip_within(int count) {
    if (count > avail_) count = avail_;
    consume(count);
  }

  const uint32_t* begin_;
  const uint32_t* next_;
  const uint32_t* end_;
  uint64_t buf_ = 0;
  int avail_ = 0;
};

}  // namespace vepro::dy10::detail
