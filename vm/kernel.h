// One VEPRO kernel: its own state (PC, call stack, registers) and the semantics of every instruction.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "peripherals/dcu.h"
#include "peripherals/mmu.h"
#include "peripherals/tmu.h"
#include "vm/code.h"
#include "vm/fault.h"
#include "vm/offset_memo.h"

namespace vepro::vm {

inline constexpr size_t kMaxCallDepth = 256;

// What a kernel shares with the machine; wired by the Machine (the composition root).
struct KernelContext {
  const Code& code;
  periph::Mmu& mmu;
  periph::Tmu& tmu;
  periph::Dcu& dcu;        // only kernel 0 may use it
  uint32_t fpl = 0;        // fixed-point fraction bits of MUL
  uint32_t dim = 3;
  std::optional<unsigned> safe_z_register;  // register holding the absolute Z of rapid moves
  unsigned clearance_register = 0;          // SCZ, SLK, SRA, SMT, SHX (docs/reference/isa.md, "Safe motion"); 0: none
  unsigned link_register = 0;
  unsigned ramp_register = 0;
  unsigned material_register = 0;           // SMT
  unsigned helix_register = 0;              // SHX
  uint64_t max_steps = 0;  // per kernel; 0 = unlimited
  // Called before every instruction when set (the debugger's undo log, the tests' injected yields).
  std::function<void(int kernel, size_t pc)> before_instruction;
  const std::atomic<bool>* cancel = nullptr;  // checked at the start of every run() slice
  OffsetMemo* offsets = nullptr;              // GCO results computed before (a job's planner); none: compute
};

enum class StepStatus {
  kRunning,     // budget used up, more to do
  kBlocked,     // kernel 0 waits in WAI or STA; the same instruction runs again when retried
  kHalted,      // kernel 0 executed END
  kRoundEnded,  // an auxiliary kernel executed END k (or TER stopped it)
  kFaulted,     // see fault()
};

class Kernel {
 public:
  Kernel(int id, const KernelContext& context);

  int id() const { return id_; }
  size_t pc() const { return progress_.pc; }  // instruction index; context.code.address(pc) is the code address
  const std::vector<size_t>& call_stack() const { return progress_.stack; }
  const periph::RegisterFile& registers() const { return *regs_; }
  // False for an auxiliary kernel before its first round: it has no registers yet.
  bool has_registers() const { return regs_ != nullptr; }
  uint64_t steps() const { return progress_.steps; }
  const std::optional<Fault>& fault() const { return progress_.fault; }
  bool in_round() const { return progress_.in_round; }
  // For kernel 0: the auxiliary kernel whose own fault kernel 0 met at WAI or STA (report that kernel's fault).
  std::optional<int> relayed_from() const { return progress_.relayed_from; }

  // Kernel 0: start at the program entry.
  void begin_program();
  // Auxiliary kernel: start a round at its block with the master's snapshot.
  void begin_round(periph::RegisterFile snapshot, size_t block_entry);
  // TER or shutdown: the round stops where it is.
  void abandon_round() { progress_.in_round = false; }
  // Executes up to `budget` instructions.
  StepStatus run(uint64_t budget);

  // Where a kernel is in its program: the part of its state a checkpoint copies as it is.
  struct Progress {
    size_t pc = 0;
    std::vector<size_t> stack;
    uint64_t steps = 0;
    bool in_round = false;
    std::optional<Fault> fault;
    std::optional<int> relayed_from;
  };
  // Everything a kernel owns, for a debugger's checkpoints (kernel 0's registers are the MMU's). Curves are
  // shared with the live kernel and copied on the next write of either side.
  struct Snapshot {
    std::optional<periph::RegisterFile> own, master;
    Progress progress;
  };
  Snapshot save();
  void restore(Snapshot& snapshot);
  // For a debugger's `set` and `jump`: the registers to edit (nullptr before an auxiliary kernel's first round)
  // and the next instruction index (the caller checks that it is one).
  periph::RegisterFile* edit_registers() { return regs_; }
  void jump_to(size_t pc) { progress_.pc = pc; }

 private:
  enum class Flow { kNext, kJumped, kBlock, kHalt, kEndRound };

#define X(id, mnemonic, shape, summary) Flow exec_##id(const isa::Instruction& in);
#include "isa/instructions.def"
#undef X

  Flow dispatch(const Slot& slot);
  Flow jump_if(bool condition, const Slot& slot);
  Flow keep_offsets(periph::Curve result);
  periph::Curve offset_of(const periph::Curve& base, int32_t radius);  // through the memo when there is one
  [[noreturn]] void fail(FaultKind kind, const std::string& what) const;
  void master_only(const char* command) const;
  void dcu_only(const char* command) const;

  // Operand access.
  int32_t value(const isa::Operand& op) const;
  int32_t index_value(const isa::Operand& op) const;  // a non-negative element/bit index
  const periph::Curve& source(const isa::Operand& op) const;
  unsigned target(const isa::Operand& op) const;  // own register index; Kk.C(i) may only be read
  std::span<const int32_t> source_axis(const isa::Operand& op) const;
  periph::Curve operand_curve(const isa::Operand& op) const;  // whole register or the one named axis
  void write_axis(unsigned reg, unsigned axis, std::vector<int32_t> values, std::vector<uint32_t> starts);
  void write_result(const isa::Operand& named, periph::Curve result);  // to C(0), or C(0.n) for an axis form
  void store_r(const isa::Operand& reg, int64_t value);  // wraps to the word, sets OF/UF
  periph::Motion motion() const;
  // OUT; axes the curve lacks come from the position registers of the kernel that owns the curve.
  void output(const periph::Curve& curve, const isa::Operand& named);

  int id_;
  KernelContext ctx_;
  periph::RegisterFile* regs_ = nullptr;        // kernel 0: the MMU's shared file; others: own_
  std::optional<periph::RegisterFile> own_;
  std::optional<periph::RegisterFile> master_;  // auxiliary kernels: the master's registers at STA, for K0.C(i)
  Progress progress_;
};

}  // namespace vepro::vm
