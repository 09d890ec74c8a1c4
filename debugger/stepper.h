// One instruction at a time over every kernel of a Machine, single-threaded, in a fixed order (the debugger's scheduler).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "vm/machine.h"

namespace vepro::debugger {

// What a kernel is doing, as the `kernels` view names it.
enum class KernelState { kRunning, kWaitingWai, kWaitingSta, kIdle, kTicked, kEnded, kFaulted };
std::string_view state_name(KernelState state);

// Kernel k's registers; throws std::invalid_argument for an auxiliary kernel that has not started a round.
const periph::RegisterFile& registers_of(const vm::Machine& machine, int k);

// Drives a Machine through Machine::step only. The schedule is deterministic: every call of try_step either
// executes exactly one instruction of that kernel or changes nothing, so replaying the same kernel sequence
// on a fresh Machine reproduces the same state (backstep relies on it). A round an STA starts is taken at
// once, so the kernel's registers and PC can be looked at before it executes anything.
class Stepper {
 public:
  Stepper(object::Program program, periph::SetpointSink& sink, vm::MachineOptions options);

  vm::Machine& machine() { return machine_; }
  const vm::Machine& machine() const { return machine_; }

  // The instruction index kernel k executes next: its PC in a round (kernel 0: until it ends); nothing when it
  // has nothing to do.
  std::optional<size_t> upcoming(int k) const;
  // Executes one instruction of kernel k; false (and nothing changed) when k cannot run now.
  bool try_step(int k);
  // After a debugger's `jump`: kernel 0 tries its (new) instruction again even if the TMU has not changed.
  void forget_block() { blocked_at_.reset(); }
  // The order kernels are tried in: `preferred` first, then 0, 1, 2, ... (as the serial run: the master until
  // it waits, then each auxiliary kernel in turn).
  std::vector<int> order(int preferred) const;
  // Executes one instruction of the first kernel in order(preferred) that can run; which one, or nothing.
  std::optional<int> advance(int preferred);

  // Kernel 0 ended (END with no round still running, or a fault). The DCU is flushed the first time.
  bool finished();
  KernelState state(int k) const;
  // The fault that stops the program as `vepro run` reports it (an auxiliary kernel's own when kernel 0 met it).
  std::optional<vm::Fault> fault() const;
  vm::RunResult result() const;

  // The machine and the schedule's own state between two steps (checkpoints of backstep).
  struct Snapshot {
    vm::Machine::Snapshot machine;
    std::vector<bool> ticked;
    bool halted = false;
    std::optional<uint64_t> blocked_at;
    bool flushed = false;
  };
  Snapshot save() { return {machine_.save(), ticked_, halted_, blocked_at_, flushed_}; }
  void restore(Snapshot& s) {
    machine_.restore(s.machine);
    ticked_ = s.ticked, halted_ = s.halted, blocked_at_ = s.blocked_at, flushed_ = s.flushed;
  }

 private:
  void take_rounds();

  vm::Machine machine_;
  std::vector<bool> ticked_;                 // TIC done in the current round
  bool halted_ = false;                      // kernel 0 executed END
  std::optional<uint64_t> blocked_at_;       // the TMU generation at which kernel 0 last found itself blocked
  bool flushed_ = false;
};

}  // namespace vepro::debugger
