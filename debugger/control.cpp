// A session's call stacks, reverse-continue (one replay that finds the previous stop) and state edits.
#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "debugger/session.h"

namespace vepro::debugger {

std::vector<Frame> Session::call_stack(int k) {
  std::vector<Frame> frames;
  std::optional<size_t> pc = stepper_->upcoming(k);
  if (!pc) return frames;
  const vm::Code& code = machine().code();
  auto frame = [&](size_t index) {
    uint32_t address = code.address(index);
    frames.push_back(Frame{address, symbols_.label_of(address), symbols_.where(address)});
  };
  frame(*pc);
  const std::vector<size_t>& returns = machine().kernel(k).call_stack();
  for (auto it = returns.rbegin(); it != returns.rend(); ++it) frame(*it - 1);  // the JSR before each return point
  return frames;
}

// Replays the history once, noting before each instruction of the selected kernel whether a breakpoint holds
// there or a watch has changed since the previous one; then backsteps to the last such point.
Stop Session::reverse_continue() {
  const size_t now = history_.size();
  std::vector<Watch> seen = watches_;
  std::optional<size_t> target;
  std::string why;
  rebuild();
  for (Watch& w : seen) read_watch(w);
  for (size_t i = 0; i < now; ++i) {
    if (interrupt_ && interrupt_->exchange(false)) {  // the session stays where the replay got to, as backstep's
      checkpoints_.truncate(i);
      history_.resize(i);
      std::erase_if(edits_, [i](const Edit& e) { return e.at > i; });
      replay_edits(i);
      for (Watch& w : watches_) read_watch(w);
      show(kernel_);
      return Stop{Stop::Reason::kInterrupted, kernel_,
                  {"interrupted: reverse-continue stopped at instruction " + std::to_string(i) + " of " + std::to_string(now)}};
    }
    replay_edits(i);
    if (kernel_of(history_[i]) == kernel_ && i > 0) {
      std::string note;
      if (std::optional<size_t> pc = stepper_->upcoming(kernel_)) {
        const uint32_t address = machine().code().address(*pc);
        for (const Breakpoint& b : breakpoints_) {
          if (b.address && *b.address != address) continue;
          try {
            if (b.condition && !b.condition->evaluate(context(kernel_))) continue;
          } catch (const std::exception&) {
            continue;  // as a forward run, which notes it and stops; going back, an unreadable condition is no stop
          }
          note = "breakpoint " + std::to_string(b.id) + " (" + b.spec + ")";
          break;
        }
      }
      for (Watch& w : seen) {
        std::string before = w.value;
        uint64_t print = w.print;
        read_watch(w);
        if ((w.value != before || w.print != print) && note.empty())
          note = "watch " + std::to_string(w.id) + " (" + w.spec + "): " + before + " -> " + w.value;
      }
      if (!note.empty()) target = i, why = note;
    }
    if (!stepper_->try_step(kernel_of(history_[i]))) throw std::logic_error("reverse-continue: the replay diverged from the recorded schedule");
  }
  uint64_t count = 0;
  for (size_t i = target.value_or(0); i < now; ++i) count += kernel_of(history_[i]) == kernel_;
  if (!target) count = UINT64_MAX;  // back to the start
  backstep(count);
  Stop stop{target ? Stop::Reason::kBreakpoint : Stop::Reason::kDone, kernel_, {}};
  stop.notes.push_back(target ? "reverse-continue: back at " + why
                              : "reverse-continue: no earlier breakpoint or watch change: back at the start");
  if (target && why.starts_with("watch")) stop.reason = Stop::Reason::kWatch;
  return stop;
}

void Session::apply(const Edit& e) {
  vm::Machine& m = machine();
  switch (e.kind) {
    case Edit::Kind::kMemory: m.edit_mmu().edit_memory().set_word(e.index, static_cast<uint32_t>(e.value)); return;
    case Edit::Kind::kJump:
      m.edit_kernel(e.kernel).jump_to(static_cast<size_t>(e.index));
      if (e.kernel == 0) stepper_->forget_block();
      return;
    default: break;
  }
  periph::RegisterFile* regs = m.edit_kernel(e.kernel).edit_registers();
  if (!regs) throw std::invalid_argument("kernel " + std::to_string(e.kernel) + " has no registers before its first round");
  if (e.kind == Edit::Kind::kFlag) regs->set_flag(static_cast<periph::Flag>(e.index), e.value != 0);
  else regs->set_r(static_cast<int>(e.index), static_cast<int32_t>(e.value));
}

void Session::replay_edits(uint64_t position) {
  for (const Edit& e : edits_)
    if (e.at == position) apply(e);
}

void Session::edit(Edit e) {
  if (e.kernel < 0 || e.kernel >= machine().kernel_count())
    throw std::invalid_argument("kernel " + std::to_string(e.kernel) + " does not exist");
  e.at = history_.size();
  apply(e);  // throws before anything is recorded
  edits_.push_back(e);
  for (Watch& w : watches_) read_watch(w);
}

void Session::set_register(int k, unsigned index, int32_t value) {
  if (index >= static_cast<unsigned>(periph::kStatusRegister))
    throw std::invalid_argument("R(" + std::to_string(index) + ") cannot be set: R(0)..R(1022) can (S is set by flag)");
  edit(Edit{0, Edit::Kind::kRegister, k, index, value});
}

void Session::set_flag(int k, periph::Flag flag, bool on) {
  edit(Edit{0, Edit::Kind::kFlag, k, static_cast<int64_t>(flag), on});
}

void Session::set_memory(uint32_t address, uint32_t value) { edit(Edit{0, Edit::Kind::kMemory, 0, address, value}); }

void Session::jump(int k, uint32_t address) {
  std::optional<size_t> index = machine().code().index_of(address);
  if (!index) throw std::invalid_argument(hex_address(address) + " is not the address of an instruction");
  if (k < 0 || k >= machine().kernel_count() || !stepper_->upcoming(k))
    throw std::invalid_argument("kernel " + std::to_string(k) + " has nothing to run: it cannot jump");
  edit(Edit{0, Edit::Kind::kJump, k, static_cast<int64_t>(*index), 0});
}

}  // namespace vepro::debugger
