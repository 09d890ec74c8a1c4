// Snapshots of a session's machine at points of its history, so that backstep replays from the nearest one.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <vector>

#include "debugger/stepper.h"

namespace vepro::debugger {

struct CheckpointOptions {
  // A checkpoint is due once the instructions since the last one took this long to execute (an OUT or a GCO
  // of a large curve costs milliseconds, a MOV nanoseconds: time, not a count, bounds the replay) ...
  std::chrono::nanoseconds interval{std::chrono::milliseconds(10)};
  // ... or after this many instructions, whichever comes first.
  uint64_t instructions = 1 << 16;
  // What the checkpoints and the schedule history may hold together (each snapshot's kernel and TMU slots,
  // register files, the curves only they keep alive; the history's runs); past it every other checkpoint is
  // dropped and the interval doubles (a backstep further back replays longer, never wrongly).
  size_t budget_bytes = size_t{256} << 20;
};

class Checkpoints {
 public:
  explicit Checkpoints(CheckpointOptions options = {}) : initial_(options), options_(options), interval_(options.interval) {}

  // After the instruction that made the history `position` long, which took `took` to execute: takes a
  // checkpoint of the stepper (and the sink's length `rows`) when one is due. `history` is what the history
  // holds, counted against the same budget.
  void stepped(uint64_t position, std::chrono::nanoseconds took, size_t rows, Stepper& stepper, size_t history = 0);

  struct Entry {
    uint64_t position = 0;  // instructions executed before it
    size_t rows = 0;        // setpoints the sink held
    Stepper::Snapshot snapshot;
  };
  // The latest checkpoint at or before `position`; nullptr when there is none (replay from the start).
  Entry* nearest(uint64_t position);
  // Drops the checkpoints after `position` (the history was cut there).
  void truncate(uint64_t position);
  void clear();  // every checkpoint, and the intervals back to the options

  size_t count() const { return entries_.size(); }
  size_t bytes() const { return bytes_; }

 private:
  void account(const Entry& entry, int sign);
  void thin();

  CheckpointOptions initial_;  // as given: clear() starts over with it
  CheckpointOptions options_;  // its instruction count doubled by each thinning
  std::chrono::nanoseconds interval_;
  std::chrono::nanoseconds since_{0};  // execution time since the last checkpoint
  uint64_t last_ = 0;                  // its position
  std::vector<Entry> entries_;         // by position
  std::map<const periph::Curve*, size_t> curves_;  // curves held by checkpoints: how many register files
  size_t bytes_ = 0;
  size_t history_ = 0;  // the history's bytes at the last checkpoint
};

}  // namespace vepro::debugger
