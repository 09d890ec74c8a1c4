// Checkpoint policy and memory accounting for backstep: when to snapshot, which one to replay from, the budget.
#include "debugger/checkpoints.h"

#include <algorithm>
#include <functional>

namespace vepro::debugger {

namespace {

// Every register file a snapshot holds (each kernel's own and STA copy, the shared file, the TMU's).
void for_each_file(const Stepper::Snapshot& s, const std::function<void(const periph::RegisterFile&)>& f) {
  for (const vm::Kernel::Snapshot& k : s.machine.kernels) {
    if (k.own) f(*k.own);
    if (k.master) f(*k.master);
  }
  f(s.machine.shared);
  for (const auto& slot : s.machine.tmu.slots) {
    if (slot.pending_start) f(*slot.pending_start);
    if (slot.published) f(*slot.published);
  }
}

size_t curve_bytes(const periph::Curve& c) {
  return c.length() * static_cast<size_t>(c.dimension()) * sizeof(int32_t) + c.piece_count() * sizeof(uint32_t);
}

}  // namespace

void Checkpoints::account(const Entry& entry, int sign) {
  // The slots themselves: an empty register file's place in a kernel's or a TMU slot's optional costs its
  // 4 KiB too (16 kernels make a snapshot of some 270 KiB before a single register is set).
  const Stepper::Snapshot& s = entry.snapshot;
  const size_t slots = sizeof(Entry) + s.machine.kernels.capacity() * sizeof(vm::Kernel::Snapshot) +
                       s.machine.tmu.slots.capacity() * sizeof(decltype(s.machine.tmu.slots)::value_type) + s.ticked.capacity() / 8 +
                       s.machine.dcu.block.axes.capacity() * sizeof(int32_t) + s.machine.dcu.events.size() * sizeof(int32_t);
  for (const vm::Kernel::Snapshot& k : s.machine.kernels) bytes_ = sign > 0 ? bytes_ + k.progress.stack.capacity() * sizeof(size_t)
                                                                             : bytes_ - k.progress.stack.capacity() * sizeof(size_t);
  bytes_ = sign > 0 ? bytes_ + slots : bytes_ - slots;
  for_each_file(entry.snapshot, [&](const periph::RegisterFile& file) {
    size_t own = static_cast<size_t>(file.curve_count()) * sizeof(periph::CurveSlot);  // the file's place: above
    bytes_ = sign > 0 ? bytes_ + own : bytes_ - own;
    for (int i = 0; i < file.curve_count(); ++i) {
      const periph::Curve& c = file.c(i);
      if (c.length() == 0) continue;
      if (sign > 0) {
        if (curves_[&c]++ == 0) bytes_ += curve_bytes(c);
      } else if (auto it = curves_.find(&c); it != curves_.end() && --it->second == 0) {
        bytes_ -= curve_bytes(c);
        curves_.erase(it);
      }
    }
  });
}

void Checkpoints::stepped(uint64_t position, std::chrono::nanoseconds took, size_t rows, Stepper& stepper, size_t history) {
  since_ += took;
  if (since_ < interval_ && position - last_ < options_.instructions) return;
  history_ = history;
  entries_.push_back(Entry{position, rows, stepper.save()});
  account(entries_.back(), +1);
  since_ = std::chrono::nanoseconds(0);
  last_ = position;
  if (bytes_ + history_ > options_.budget_bytes) thin();
}

// Keeps every other checkpoint (the newest always), so that the replay bound doubles but memory halves; a
// last one that alone does not fit goes too (a backstep then replays from the start: slower, never wrong).
void Checkpoints::thin() {
  while (bytes_ + history_ > options_.budget_bytes && !entries_.empty()) {
    std::vector<Entry> kept;
    for (size_t i = 0; i < entries_.size(); ++i) {
      if (entries_.size() > 1 && (entries_.size() - 1 - i) % 2 == 0) kept.push_back(std::move(entries_[i]));
      else account(entries_[i], -1);
    }
    entries_ = std::move(kept);
    if (interval_ < std::chrono::nanoseconds::max() / 2) interval_ *= 2;
    if (options_.instructions < UINT64_MAX / 2) options_.instructions *= 2;
  }
}

Checkpoints::Entry* Checkpoints::nearest(uint64_t position) {
  auto it = std::upper_bound(entries_.begin(), entries_.end(), position,
                             [](uint64_t p, const Entry& e) { return p < e.position; });
  return it == entries_.begin() ? nullptr : &*std::prev(it);
}

void Checkpoints::truncate(uint64_t position) {
  while (!entries_.empty() && entries_.back().position > position) {
    account(entries_.back(), -1);
    entries_.pop_back();
  }
  last_ = entries_.empty() ? 0 : entries_.back().position;
  since_ = std::chrono::nanoseconds(0);
}

void Checkpoints::clear() {
  entries_.clear();
  curves_.clear();
  bytes_ = 0;
  history_ = 0;
  options_ = initial_;
  interval_ = initial_.interval;
  last_ = 0;
  since_ = std::chrono::nanoseconds(0);
}

}  // namespace vepro::debugger
