// The TMU: rounds of the auxiliary kernels (STA, TIC, END k, TER) and the master's WAI, with deadlock checks.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "fault.h"
#include "mmu.h"

namespace vepro::periph {

inline constexpr int kMaxKernels = 32;  // kernel 0 plus 31 auxiliaries: one mask bit each (bit k-1 = kernel k)

// A fault an auxiliary kernel hit during a round, kept for the master to report when it next looks at the
// kernel: the master's progress, not thread timing, decides when the machine stops.
struct KernelFault {
  int kernel = 0;
  FaultKind kind = FaultKind::kKernel;
  std::string message;  // complete, located text
};

// A KernelFault rethrown in the master when it looks at the kernel (WAI, STA).
class RelayedFault : public FaultError {
 public:
  explicit RelayedFault(const KernelFault& f) : FaultError(f.kind, f.message), kernel_(f.kernel) {}
  int kernel() const { return kernel_; }

 private:
  int kernel_;
};

// Thread-safe: the master (kernel 0) and each auxiliary kernel call it from their own threads. Every query
// is non-blocking so that a single-threaded scheduler can drive it too; `wait_change` and `wait_for_round`
// block for the threaded machine.
class Tmu {
 public:
  explicit Tmu(int kernel_count);
  int kernel_count() const { return static_cast<int>(slots_.size()); }

  // Throws a kernel fault for a mask naming kernel 0 or a kernel beyond the count.
  void check_mask(uint32_t mask, const char* command) const;

  // --- master side
  // A round of k is still running (STA must wait for it to end).
  bool busy(int k) const;
  // Starts a round of k with its register snapshot. Throws the fault k hit in its previous round, if any.
  void start(int k, RegisterFile snapshot);

  enum class WaitState { kReady, kPending };
  // kReady when every kernel in the mask has TICed in its current round; kPending while one of them may
  // still do so. Throws a deadlock fault for a kernel that cannot (never started, ended without TIC,
  // terminated) and rethrows a fault a kernel hit.
  WaitState check_wait(uint32_t mask) const;
  void mark_waited(uint32_t mask);
  // WAI without operand: kernels started and not yet waited for.
  uint32_t unwaited_mask() const;
  void terminate(uint32_t mask);
  // Kernel k's registers as it published them with TIC; only after WAI for k (else a kernel fault).
  const RegisterFile& published(int k) const;
  // After the master's END: the first (lowest) kernel's unreported fault, once no round is running.
  std::optional<KernelFault> pending_fault() const;
  bool any_busy() const;

  // --- auxiliary side
  // The snapshot of a newly started round, or nothing if none is waiting.
  std::optional<RegisterFile> take_round(int k);
  void tic(int k, RegisterFile published);
  void end_round(int k);
  void fail_round(int k, KernelFault fault);
  bool stop_requested(int k) const;
  bool has_round(int k) const;  // a start is waiting to be taken

  // --- threads. Each sleeper has its own condition variable, so a transition wakes only the thread that
  // can act on it: a round start wakes that kernel, an auxiliary kernel's TIC, END k or fault the master.
  // Every transition bumps the generation; the master reads it, checks state, and if not ready sleeps until
  // an auxiliary kernel (or shutdown) moves it on. Master-side transitions wake nobody: the master made them.
  uint64_t generation() const;
  void wait_change(uint64_t seen);
  // An auxiliary kernel's sleep: until a round of k is waiting to be taken or the TMU shuts down.
  void wait_for_round(int k);
  void shutdown();
  bool is_shut_down() const;

 private:
  struct Slot {
    bool running = false;     // the kernel's thread is inside a round (from start to END k)
    bool live = false;        // the master's view: started and neither ended nor terminated
    bool ticked = false;      // TIC in the current round
    bool waited = false;      // the master has WAIted for the current round
    bool terminated = false;  // TER hit the current round
    std::optional<RegisterFile> pending_start;
    std::optional<RegisterFile> published;
    std::optional<KernelFault> fault;
    uint64_t rounds = 0;      // rounds started so far
  };
  const Slot& slot(int k) const;
  Slot& slot(int k);
  // Under the lock: bump the generation after a transition and wake the master, or nobody.
  void changed_by_master() { ++generation_; }
  void changed_by_kernel();

  mutable std::mutex mutex_;
  std::condition_variable master_wakes_;
  std::vector<std::condition_variable> round_waiting_;  // one per kernel: a start (or shutdown) is there
  uint64_t generation_ = 0;  // bumped by every transition
  std::vector<Slot> slots_;
  // Polled by every auxiliary instruction, hence lock-free.
  std::vector<std::atomic<bool>> stop_;
  std::atomic<bool> shutdown_{false};

 public:
  // The round state of every kernel, for a debugger's checkpoints (single-threaded use only).
  struct Snapshot {
    std::vector<Slot> slots;
    uint64_t generation = 0;
    std::vector<bool> stop;
  };
  Snapshot save();
  void restore(Snapshot& snapshot);
};

}  // namespace vepro::periph
