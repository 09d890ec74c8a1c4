// Bounds-checked register and memory access.
#include "mmu.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "fault.h"

namespace vepro::periph {

const char* flag_name(Flag flag) {
  static const char* const names[kFlagCount] = {"EF", "LT", "ZF", "GT", "OF", "UF", "LI", "OE"};
  return names[static_cast<uint32_t>(flag)];
}

RegisterFile::RegisterFile(int curve_registers) {
  if (curve_registers < 1 || curve_registers > kRegisterCount)
    fault(FaultKind::kRegister, "NCR " + std::to_string(curve_registers) + " is outside 1..1024");
  curves_.resize(static_cast<size_t>(curve_registers));
}

int32_t RegisterFile::r(int index) const {
  if (index < 0 || index >= kRegisterCount)
    fault(FaultKind::kRegister, "R(" + std::to_string(index) + ") is outside R(0)..R(1023)");
  return r_[static_cast<size_t>(index)];
}

void RegisterFile::set_r(int index, int32_t value) {
  if (index == kStatusRegister) fault(FaultKind::kRegister, "R(1023) is the read-only status register S");
  if (index < 0 || index >= kRegisterCount)
    fault(FaultKind::kRegister, "R(" + std::to_string(index) + ") is outside R(0)..R(1022)");
  r_[static_cast<size_t>(index)] = value;
}

void RegisterFile::set_flag(Flag f, bool on) {
  uint32_t bit = 1u << static_cast<uint32_t>(f);
  uint32_t s = on ? status() | bit : status() & ~bit;
  r_[kStatusRegister] = static_cast<int32_t>(s);
}

void RegisterFile::set_compare(int64_t difference) {
  set_flag(Flag::LT, difference < 0);
  set_flag(Flag::ZF, difference == 0);
  set_flag(Flag::GT, difference > 0);
}

RegisterFile RegisterFile::share() {
  RegisterFile copy(curve_count());
  copy.r_ = r_;
  for (size_t i = 0; i < curves_.size(); ++i) copy.curves_[i].share_from(curves_[i]);
  return copy;
}

CurveSlot& RegisterFile::slot(int index) {
  if (index < 0 || index >= curve_count())
    fault(FaultKind::kRegister,
          "C(" + std::to_string(index) + ") is outside C(0)..C(" + std::to_string(curve_count() - 1) + ") (NCR)");
  return curves_[static_cast<size_t>(index)];
}

const CurveSlot& RegisterFile::slot(int index) const { return const_cast<RegisterFile*>(this)->slot(index); }

MemoryImage::MemoryImage(std::vector<MemorySegment> segments) : segments_(std::move(segments)) {
  std::sort(segments_.begin(), segments_.end(), [](auto& a, auto& b) { return a.address < b.address; });
  for (size_t i = 0; i < segments_.size(); ++i) {
    if (segments_[i].address % 4 != 0)
      throw std::invalid_argument("memory segment at " + std::to_string(segments_[i].address) + " is not word aligned");
    if (i > 0 && segments_[i - 1].address + 4ull * segments_[i - 1].words.size() > segments_[i].address)
      throw std::invalid_argument("memory segments at " + std::to_string(segments_[i - 1].address) + " and " +
                                  std::to_string(segments_[i].address) + " overlap");
  }
}

const MemorySegment* MemoryImage::find(int64_t address) const {
  auto it = std::upper_bound(segments_.begin(), segments_.end(), address,
                             [](int64_t a, const MemorySegment& s) { return a < int64_t{s.address}; });
  if (it == segments_.begin()) return nullptr;
  --it;
  return address < int64_t{it->address} + 4 * static_cast<int64_t>(it->words.size()) ? &*it : nullptr;
}

uint32_t MemoryImage::word(int64_t address) const {
  if (address % 4 != 0) fault(FaultKind::kMemory, "memory address " + std::to_string(address) + " is not word aligned");
  const MemorySegment* s = find(address);
  if (!s) fault(FaultKind::kMemory, "memory address " + std::to_string(address) + " holds no data (outside every segment of the image)");
  return s->words[static_cast<size_t>((address - s->address) / 4)];
}

void MemoryImage::set_word(int64_t address, uint32_t value) {
  word(address);  // the same faults as a read
  MemorySegment& s = segments_[static_cast<size_t>(find(address) - segments_.data())];
  s.words[static_cast<size_t>((address - s.address) / 4)] = value;
}

std::span<const uint32_t> MemoryImage::words(int64_t first, int64_t last) const {
  std::string range = "memory bytes " + std::to_string(first) + ".." + std::to_string(last);
  if (first > last) fault(FaultKind::kMemory, range + " run backwards");
  if (first % 4 != 0 || (last + 1) % 4 != 0)
    fault(FaultKind::kMemory, range + " do not cover whole words (start must be a multiple of 4, end one less)");
  const MemorySegment* s = find(first);
  if (!s || s != find(last)) fault(FaultKind::kMemory, range + " are not inside one data segment of the image");
  return std::span<const uint32_t>(s->words).subspan(static_cast<size_t>((first - s->address) / 4),
                                                     static_cast<size_t>((last - first + 1) / 4));
}

std::span<const uint32_t> MemoryImage::words_from(int64_t first) const {
  const MemorySegment* s = find(first);
  if (first % 4 != 0 || !s) fault(FaultKind::kMemory, "memory address " + std::to_string(first) + " holds no data");
  return std::span<const uint32_t>(s->words).subspan(static_cast<size_t>((first - s->address) / 4));
}

}  // namespace vepro::periph
