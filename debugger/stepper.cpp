// The debugger's single-threaded schedule over Machine::step, with the bookkeeping its views need.
#include "debugger/stepper.h"

#include <stdexcept>

namespace vepro::debugger {

std::string_view state_name(KernelState state) {
  switch (state) {
    case KernelState::kRunning: return "running";
    case KernelState::kWaitingWai: return "waiting in WAI";
    case KernelState::kWaitingSta: return "waiting in STA";
    case KernelState::kIdle: return "idle";
    case KernelState::kTicked: return "running, TIC sent";
    case KernelState::kEnded: return "ended";
    case KernelState::kFaulted: return "faulted";
  }
  return "?";
}

namespace {

// Every setpoint reaches the sink as it is made, so the debugger's `out` view and backstep see it at once.
vm::MachineOptions single_stepped(vm::MachineOptions options) {
  options.threaded = false;
  options.dcu_block_rows = 1;
  return options;
}

}  // namespace

const periph::RegisterFile& registers_of(const vm::Machine& machine, int k) {
  if (k < 0 || k >= machine.kernel_count())
    throw std::invalid_argument("kernel " + std::to_string(k) + " does not exist: the machine has kernels 0.." +
                                std::to_string(machine.kernel_count() - 1));
  const vm::Kernel& kernel = machine.kernel(k);
  if (!kernel.has_registers())
    throw std::invalid_argument("kernel " + std::to_string(k) + " has not started a round: it has no registers yet");
  return kernel.registers();
}

Stepper::Stepper(object::Program program, periph::SetpointSink& sink, vm::MachineOptions options)
    : machine_(std::move(program), sink, single_stepped(std::move(options))),
      ticked_(static_cast<size_t>(machine_.kernel_count()), false) {}

std::optional<size_t> Stepper::upcoming(int k) const {
  const vm::Kernel& kernel = machine_.kernel(k);
  if (kernel.fault()) return std::nullopt;
  if (k == 0) return halted_ ? std::nullopt : std::optional<size_t>(kernel.pc());
  if (kernel.in_round()) return kernel.pc();
  return std::nullopt;
}

void Stepper::take_rounds() {
  for (int k = 1; k < machine_.kernel_count(); ++k)
    if (!machine_.kernel(k).in_round() && machine_.code().block(k) && machine_.tmu().has_round(k)) {
      machine_.take_round(k);
      ticked_[static_cast<size_t>(k)] = false;
    }
}

bool Stepper::try_step(int k) {
  std::optional<size_t> pc = upcoming(k);
  if (!pc) return false;
  // A blocked master stays blocked until some kernel changes the TMU's state.
  if (k == 0 && blocked_at_ && *blocked_at_ == machine_.tmu().generation()) return false;
  uint64_t generation = machine_.tmu().generation();
  vm::StepStatus status = machine_.step(k);
  if (status == vm::StepStatus::kBlocked) {
    blocked_at_ = generation;
    return false;
  }
  blocked_at_.reset();
  auto ki = static_cast<size_t>(k);
  if (status == vm::StepStatus::kHalted) halted_ = true;
  if (status == vm::StepStatus::kRoundEnded) ticked_[ki] = false;
  else if (status != vm::StepStatus::kFaulted && machine_.code()[*pc].in.op == isa::Op::TIC_N) ticked_[ki] = true;
  take_rounds();
  return true;
}

std::vector<int> Stepper::order(int preferred) const {
  std::vector<int> kernels{preferred};
  for (int k = 0; k < machine_.kernel_count(); ++k)
    if (k != preferred) kernels.push_back(k);
  return kernels;
}

std::optional<int> Stepper::advance(int preferred) {
  for (int k : order(preferred))
    if (try_step(k)) return k;
  return std::nullopt;
}

bool Stepper::finished() {
  const vm::Kernel& master = machine_.kernel(0);
  bool done = master.fault() || (halted_ && !machine_.tmu().any_busy());
  if (done && !flushed_) {
    machine_.finish_output();
    flushed_ = true;
  }
  return done;
}

KernelState Stepper::state(int k) const {
  const vm::Kernel& kernel = machine_.kernel(k);
  if (kernel.fault()) return KernelState::kFaulted;
  if (k == 0) {
    if (halted_) return KernelState::kEnded;
    if (blocked_at_) return machine_.code()[kernel.pc()].in.op == isa::Op::WAI_N ? KernelState::kWaitingWai
                                                                                 : KernelState::kWaitingSta;
    return KernelState::kRunning;
  }
  if (kernel.in_round()) return ticked_[static_cast<size_t>(k)] ? KernelState::kTicked : KernelState::kRunning;
  return KernelState::kIdle;
}

std::optional<vm::Fault> Stepper::fault() const {
  const vm::Kernel& master = machine_.kernel(0);
  if (master.fault()) {
    const vm::Kernel& culprit = master.relayed_from() ? machine_.kernel(*master.relayed_from()) : master;
    return culprit.fault() ? culprit.fault() : master.fault();
  }
  if (auto pending = machine_.tmu().pending_fault()) return machine_.kernel(pending->kernel).fault();
  return std::nullopt;
}

vm::RunResult Stepper::result() const {
  vm::RunResult r;
  for (int k = 0; k < machine_.kernel_count(); ++k) r.instructions.push_back(machine_.kernel(k).steps());
  r.setpoints = machine_.dcu().setpoints();
  r.fault = fault();
  return r;
}

}  // namespace vepro::debugger
