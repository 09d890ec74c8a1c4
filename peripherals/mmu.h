// The MMU: the read-only memory image and the register files (R with S in its last element, curves C).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "curve.h"

namespace vepro::periph {

inline constexpr int kRegisterCount = 1024;
inline constexpr int kStatusRegister = kRegisterCount - 1;  // R(1023) is S, read-only

// Status flags, one bit each in S (bit order of §5.4.1's list).
enum class Flag : uint32_t { EF = 0, LT, ZF, GT, OF, UF, LI, OE };
inline constexpr int kFlagCount = 8;
const char* flag_name(Flag flag);

// One kernel's view of the registers: kernel 0's is the machine's shared file, an auxiliary kernel works on a
// copy-on-write snapshot of it. Every index is checked.
class RegisterFile {
 public:
  explicit RegisterFile(int curve_registers);

  int32_t r(int index) const;
  void set_r(int index, int32_t value);  // R(1023) = S is read-only
  // The position registers R(1..dim) of the DCU (axis k is R(k)).
  std::span<int32_t> position(int dim) { return std::span<int32_t>(r_).subspan(1, static_cast<size_t>(dim)); }
  std::span<const int32_t> r_values(int first, int count) const {
    return std::span<const int32_t>(r_).subspan(static_cast<size_t>(first), static_cast<size_t>(count));
  }
  int curve_count() const { return static_cast<int>(curves_.size()); }
  const Curve& c(int index) const { return slot(index).get(); }
  Curve& edit_c(int index) { return slot(index).edit(); }
  void set_c(int index, Curve curve) { slot(index).assign(std::move(curve)); }
  void share_c(int dst, int src) { slot(dst).share_from(slot(src)); }
  void clear_c(int index) { slot(index).clear(); }

  uint32_t status() const { return static_cast<uint32_t>(r_[kStatusRegister]); }
  bool flag(Flag f) const { return status() >> static_cast<uint32_t>(f) & 1u; }
  void set_flag(Flag f, bool on);
  // LT/ZF/GT from the sign of a difference (CMP, SGN); EF, OF, UF, LI, OE are untouched.
  void set_compare(int64_t difference);

  // A copy that shares every curve (both sides copy on their next write); taken by kernel 0 at STA.
  RegisterFile share();

 private:
  CurveSlot& slot(int index);
  const CurveSlot& slot(int index) const;

  std::array<int32_t, kRegisterCount> r_{};
  std::vector<CurveSlot> curves_;
};

// Words placed at a byte address (a multiple of 4).
struct MemorySegment {
  uint32_t address = 0;
  std::vector<uint32_t> words;
};

// The memory image as loaded from the .vbin: segments of 32-bit words, byte addressed, never written at run
// time. An access must lie inside one segment; the gaps between them hold nothing.
class MemoryImage {
 public:
  MemoryImage() = default;
  // Segments must not overlap (std::invalid_argument otherwise); they are sorted here.
  explicit MemoryImage(std::vector<MemorySegment> segments);

  // The word at a byte address.
  uint32_t word(int64_t byte_address) const;
  // Words covering bytes first..last inclusive, first <= last; first and last + 1 must be word aligned.
  std::span<const uint32_t> words(int64_t first_byte, int64_t last_byte) const;
  // From a byte address to the end of its segment (DDY without a range: the image says how long it is).
  std::span<const uint32_t> words_from(int64_t first_byte) const;
  // A debugger's `set mem`: replaces the word at a byte address (FaultError where there is none).
  void set_word(int64_t byte_address, uint32_t value);

 private:
  const MemorySegment* find(int64_t byte_address) const;
  std::vector<MemorySegment> segments_;
};

// The unit of Fig. 5-4 that owns the memory and the registers the kernels share through kernel 0.
class Mmu {
 public:
  Mmu(MemoryImage memory, int curve_registers) : memory_(std::move(memory)), shared_(curve_registers) {}

  const MemoryImage& memory() const { return memory_; }
  MemoryImage& edit_memory() { return memory_; }  // a debugger's `set mem` only
  RegisterFile& shared() { return shared_; }
  const RegisterFile& shared() const { return shared_; }
  RegisterFile snapshot() { return shared_.share(); }

 private:
  MemoryImage memory_;
  RegisterFile shared_;
};

}  // namespace vepro::periph
