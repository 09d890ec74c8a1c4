// A debugging session: a program on the debugger's schedule, breakpoints, watches, undo by replay, tracing.
#pragma once

#include <atomic>
#include <cstdint>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "debugger/checkpoints.h"
#include "debugger/expression.h"
#include "debugger/history.h"
#include "debugger/stepper.h"
#include "debugger/symbols.h"
#include "debugger/tracer.h"

namespace vepro::debugger {

struct SessionOptions {
  vm::MachineOptions machine;            // kernels, max_steps, safe-Z register (threaded is ignored)
  std::vector<std::string> source_dirs;  // where to look for the source files of the line table
  CheckpointOptions checkpoints;         // how often backstep's snapshots are taken, and their memory
};

struct Breakpoint {
  int id = 0;
  std::optional<uint32_t> address;       // none: a condition checked before every instruction
  std::optional<Expression> condition;   // evaluated in the kernel about to execute
  std::string spec;                      // as typed, for the list
  uint64_t hits = 0;
};

struct Watch {
  int id = 0;
  int kernel = 0;                                // whose registers
  std::variant<Expression, CurveName> target;    // a value (register, flag, memory word) or a curve register
  std::string spec;
  std::string value;                             // as last seen
  uint64_t print = 0;                            // a curve's fingerprint: a change of values the summary hides
};

// One frame of a kernel's call stack: frame 0 is its next instruction, each further one a JSR still to return.
struct Frame {
  uint32_t address = 0;  // the instruction (for a caller: its JSR)
  std::string label;     // "Loop+8", or ""
  std::string where;     // "table5-5.vasm:48", or ""
};

// A change a person made to the state (`set`, `jump`), replayed at the same point of the schedule by backstep.
struct Edit {
  enum class Kind { kRegister, kFlag, kMemory, kJump };
  uint64_t at = 0;  // executed instructions when it was made
  Kind kind = Kind::kRegister;
  int kernel = 0;
  int64_t index = 0;  // register, flag, byte address or instruction index
  int64_t value = 0;
};

// Why a run command returned, and what to tell the user about it.
struct Stop {
  enum class Reason { kDone, kBreakpoint, kWatch, kUntil, kFault, kEnded, kStuck, kInterrupted };
  Reason reason = Reason::kDone;
  int kernel = 0;                  // the kernel the stop is about (its next instruction is shown)
  std::vector<std::string> notes;  // "breakpoint 1 (Loop) hit by kernel 0", "watch 2 K2 Y: 0 -> 1000", ...
};

// What the last backstep undid.
struct Undo {
  uint64_t undone = 0;               // instructions of the selected kernel that had run
  std::vector<uint64_t> by_kernel;   // every kernel's undone instructions (the selected one's included)
  std::vector<int> faults;           // kernels whose fault was undone (the faulting instruction never ran)
  bool at_start = false;             // fewer instructions than asked: back at the start
  bool interrupted = false;          // the replay was interrupted: the session stands where it had got to
};

class Session {
 public:
  Session(object::Program program, SessionOptions options);

  const object::Program& program() const { return *program_; }
  const Symbols& symbols() const { return symbols_; }
  vm::Machine& machine() { return stepper_->machine(); }
  Stepper& stepper() { return *stepper_; }
  const periph::SetpointBlock& output() const { return sink_.stream; }
  uint64_t executed() const { return history_.size(); }  // instructions of every kernel since the start
  const Checkpoints& checkpoints() const { return checkpoints_; }
  bool ended() { return stepper_->finished(); }

  int kernel() const { return kernel_; }
  void select_kernel(int k);  // throws std::invalid_argument beyond the machine's kernels
  EvalContext context(int kernel) { return {machine(), symbols_, kernel}; }
  EvalContext context() { return context(kernel_); }

  // Run commands; the selected kernel is the one stepped (the others run while it cannot). A stop at a
  // breakpoint, watch, fault or `until` selects the kernel it is about, as GDB's current thread follows a stop.
  Stop step(uint64_t count);
  Stop next(uint64_t count);  // as step, but a JSR runs to its return
  // `continue`. `step_over`: the selected kernel does not stop at a breakpoint where it stands (it has been shown
  // there); false when nothing has been shown yet (a DAP launch that does not stop on entry).
  Stop resume(bool step_over = true);
  Stop until(uint32_t address);  // until any kernel is about to execute the address (the selected one first)
  // Undoes the selected kernel's last `count` instructions, whatever any kernel did after the first of them,
  // and what other kernels ran just before each of them while it waited (so `step` then `backstep` is an
  // identity), by replaying the rest from the nearest checkpoint. Returns how many of its recorded steps were
  // undone (a fault counts as one though its instruction never ran); last_undo() tells what they were.
  // Throws std::invalid_argument when the kernel has executed nothing.
  uint64_t backstep(uint64_t count);
  const Undo& last_undo() const { return undo_; }
  // Kernel k has executed an instruction backstep can undo.
  bool has_history(int k) const;
  void restart();
  // Runs until the selected kernel returns from its current subroutine (throws std::invalid_argument outside one).
  Stop finish();
  // Goes back to the latest earlier point where the selected kernel was about to hit a breakpoint or a watch
  // changed (the start when there is none); the stop names it.
  Stop reverse_continue();

  // Kernel k's call stack, innermost first (empty when k has nothing to run).
  std::vector<Frame> call_stack(int k);
  // State edits (the next backstep keeps them); each throws std::invalid_argument (or periph::FaultError) when
  // the target does not exist or cannot be written. A jump moves kernel k's next instruction to a code address.
  void set_register(int k, unsigned index, int32_t value);
  void set_flag(int k, periph::Flag flag, bool on);
  void set_memory(uint32_t address, uint32_t value);
  void jump(int k, uint32_t address);

  // Throws std::invalid_argument when the spec is not an instruction address or the expression is wrong.
  const Breakpoint& add_breakpoint(std::optional<uint32_t> address, std::optional<Expression> condition, std::string spec);
  const Watch& add_watch(int kernel, std::variant<Expression, CurveName> target, std::string spec);
  bool remove(int id);
  void remove_all();
  const std::vector<Breakpoint>& breakpoints() const { return breakpoints_; }
  const std::vector<Watch>& watches() const { return watches_; }

  // Throws std::invalid_argument when the file cannot be written.
  void trace_on(const std::string& path);
  void trace_off();
  const std::string& trace_path() const { return trace_path_; }

  // Kernel k's R registers at the previous stop, to mark what the last command changed.
  const std::vector<int32_t>& previous_registers(int k) const { return previous_[static_cast<size_t>(k)]; }
  // Polled by run commands (Ctrl-C in the interactive mode).
  void set_interrupt(std::atomic<bool>* flag) { interrupt_ = flag; }

 private:
  void read_watch(Watch& watch);
  struct Goal;
  Stop run(Goal& goal);
  Stop run_until(Goal& goal);
  void rebuild();
  void replay(size_t keep);
  void remember_registers();
  bool at_resume_point(int k) const;
  const Breakpoint* breakpoint_at(int k, size_t pc, std::vector<std::string>& notes);
  void apply(const Edit& edit);
  void replay_edits(uint64_t position);  // the edits made at this many executed instructions
  void edit(Edit edit);                  // applies and records it

  std::unique_ptr<const object::Program> program_;  // stable address: Symbols refer to it
  SessionOptions options_;
  Symbols symbols_;
  periph::MemorySink sink_;
  std::unique_ptr<Stepper> stepper_;
  // Every executed instruction in order: the kernel that ran it (low 4 bits) and the kernel selected then.
  History history_;
  static uint8_t history_entry(int kernel, int selected) { return static_cast<uint8_t>(kernel | selected << 4); }
  static int kernel_of(uint8_t entry) { return entry & 0xf; }
  static int selected_of(uint8_t entry) { return entry >> 4; }
  Checkpoints checkpoints_;
  Undo undo_;
  int kernel_ = 0;
  std::vector<Breakpoint> breakpoints_;
  std::vector<Watch> watches_;
  int next_id_ = 1;
  std::vector<std::vector<int32_t>> previous_;
  // Where a kernel stands: its executed instructions and its next one.
  using Position = std::pair<uint64_t, std::optional<size_t>>;
  Position position(int k) const;
  // Where each kernel was last shown (selected when a command ended, or the kernel a stop was about): a run
  // steps over a breakpoint there, as GDB's stopped thread does. A kernel never shown at its position (a block
  // entered while another kernel was stopped) stops at a breakpoint on its first instruction.
  std::vector<std::optional<Position>> shown_;
  void show(int k);
  std::ofstream trace_;
  std::string trace_path_;
  Tracer tracer_;
  std::atomic<bool>* interrupt_ = nullptr;
  std::vector<Edit> edits_;  // in the order made
};

}  // namespace vepro::debugger
