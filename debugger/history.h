// A session's schedule history (which kernel ran each instruction, and which was selected then), run-length
// encoded: an endless loop of one kernel costs a few bytes however long it runs, so the history stays inside the
// checkpoint budget. Reads go forward or backward one entry at a time (replay, backstep) in amortised O(1).
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

namespace vepro::debugger {

class History {
 public:
  uint64_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  void push_back(uint8_t entry) {
    if (runs_.empty() || runs_.back().entry != entry) runs_.push_back(Run{size_, entry});
    ++size_;
  }
  // The entry at position i (< size()).
  uint8_t operator[](uint64_t i) const {
    if (!(at_ < runs_.size() && contains(at_, i))) {
      if (at_ + 1 < runs_.size() && contains(at_ + 1, i)) ++at_;
      else if (at_ > 0 && at_ - 1 < runs_.size() && contains(at_ - 1, i)) --at_;
      else at_ = static_cast<size_t>(std::upper_bound(runs_.begin(), runs_.end(), i, [](uint64_t p, const Run& r) { return p < r.start; }) - runs_.begin()) - 1;
    }
    return runs_[at_].entry;
  }
  // Keeps the first n entries (n <= size()).
  void resize(uint64_t n) {
    while (!runs_.empty() && runs_.back().start >= n) runs_.pop_back();
    size_ = n;
    at_ = 0;
  }
  void clear() { resize(0); }
  // Whether any entry satisfies `f`: one test per run.
  template <class F> bool any(F f) const {
    return std::any_of(runs_.rbegin(), runs_.rend(), [&f](const Run& r) { return f(r.entry); });
  }
  size_t bytes() const { return runs_.capacity() * sizeof(Run); }

 private:
  struct Run {
    uint64_t start;  // the position of its first entry; it lasts until the next run's start
    uint8_t entry;
  };
  bool contains(size_t run, uint64_t i) const {
    return runs_[run].start <= i && (run + 1 == runs_.size() ? i < size_ : i < runs_[run + 1].start);
  }

  std::vector<Run> runs_;
  uint64_t size_ = 0;
  mutable size_t at_ = 0;  // the run the last read found: the next read is usually in it or beside it
};

}  // namespace vepro::debugger
