// The composition root: builds the MMU, TMU, DCU (with its PLC) and the kernels for one program and runs them.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include "object/program.h"
#include "peripherals/dcu.h"
#include "peripherals/mmu.h"
#include "peripherals/setpoint.h"
#include "peripherals/tmu.h"
#include "vm/code.h"
#include "vm/fault.h"
#include "vm/kernel.h"
#include "vm/offset_memo.h"

namespace vepro::vm {

struct MachineOptions {
  int kernels = 1 + static_cast<int>(isa::kMaxKernel);  // kernel 0 plus the auxiliaries STA may start
  bool threaded = true;        // one OS thread per auxiliary kernel that has a block; false: all on one thread
  uint64_t max_steps = 0;      // instructions per kernel (over all its rounds); 0 = unlimited
  // R(i) holding the absolute Z of rapid moves; overrides the program's SFZ. Neither: straight rapids.
  std::optional<unsigned> safe_z_register;
  std::function<void(int kernel, size_t pc)> before_instruction;  // see KernelContext
  size_t dcu_block_rows = 4096;  // setpoints the DCU gathers before writing them to the sink (the debugger: 1)
  // Set from another thread to end the run: every kernel faults (step limit, "cancelled") at its next slice.
  const std::atomic<bool>* cancel = nullptr;
  // GCO results computed before by whoever planned the program (vm/offset_memo.h); the stream is the same.
  OffsetMemo* offsets = nullptr;
};

struct RunResult {
  std::optional<Fault> fault;          // empty: kernel 0 reached END
  std::vector<uint64_t> instructions;  // executed, per kernel
  uint64_t setpoints = 0;
};

class Machine {
 public:
  // Throws std::invalid_argument for a configuration the machine cannot run (DIM, SIL, WOR, NCR, kernels).
  Machine(object::Program program, periph::SetpointSink& sink, MachineOptions options = {});
  ~Machine();
  Machine(const Machine&) = delete;
  Machine& operator=(const Machine&) = delete;

  // From the entry to END or the first fault; the setpoints go to the sink. Call once.
  RunResult run();

  // Single-threaded stepping for a debugger (do not mix with run()): one instruction of one kernel. An idle
  // auxiliary kernel with a round waiting takes it first; one with nothing to do returns kRoundEnded.
  StepStatus step(int kernel);
  // For a debugger: an idle auxiliary kernel with a round waiting takes it (its registers become the STA
  // snapshot, its PC the block) without executing an instruction.
  void take_round(int kernel) { service(kernel, 0); }
  // Flushes the DCU once stepping is over (run() does this itself).
  void finish_output();

  // The whole state between two steps (kernels, shared registers, TMU, DCU; not the code, memory image or
  // sink), for a debugger's checkpoints. Only for single-threaded stepping.
  struct Snapshot {
    std::vector<Kernel::Snapshot> kernels;
    periph::RegisterFile shared{1};
    periph::Tmu::Snapshot tmu;
    periph::Dcu::Snapshot dcu;
  };
  Snapshot save();
  void restore(Snapshot& snapshot);

  const Kernel& kernel(int k) const { return *kernels_[static_cast<size_t>(k)]; }
  // For a debugger's `set` and `jump` between steps (never during run()).
  Kernel& edit_kernel(int k) { return *kernels_[static_cast<size_t>(k)]; }
  periph::Mmu& edit_mmu() { return mmu_; }
  int kernel_count() const { return static_cast<int>(kernels_.size()); }
  const Code& code() const { return code_; }
  const periph::Mmu& mmu() const { return mmu_; }
  const periph::Dcu& dcu() const { return dcu_; }
  const periph::Tmu& tmu() const { return tmu_; }
  // The PLC register P (the Dcu hands out its Plc only non-const).
  const periph::Plc& plc() { return dcu_.plc(); }

 private:
  // An auxiliary kernel's slice of work; nothing when it has no round to run.
  std::optional<StepStatus> service(int k, uint64_t budget);
  // Takes a waiting round of kernel k and runs it to its end on the calling thread; false when none waits
  // (or another thread took it first: the TMU hands each round to one taker).
  bool run_round(int k);
  void aux_thread(int k);
  RunResult run_threaded();
  RunResult run_serial();
  RunResult result();

  object::Program program_;
  MachineOptions options_;
  Code code_;
  periph::Mmu mmu_;
  periph::Tmu tmu_;
  periph::Dcu dcu_;
  std::vector<std::unique_ptr<Kernel>> kernels_;
  std::vector<std::thread> threads_;
  bool started_ = false;
};

}  // namespace vepro::vm
