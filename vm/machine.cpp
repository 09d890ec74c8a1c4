// Wiring of the machine and its two schedulers: one thread per kernel, or every kernel interleaved on one thread.
#include "machine.h"

#include "object/config.h"

#include <stdexcept>
#include <string>

namespace vepro::vm {

namespace {

constexpr uint64_t kSlice = 1 << 14;  // instructions between an auxiliary kernel's checks for TER

object::Program validated(object::Program p, const MachineOptions& o) {
  const object::Config& c = p.config;
  auto bad = [](const std::string& what) { throw std::invalid_argument(what); };
  if (const auto problems = object::config_problems(c); !problems.empty()) bad(problems.front().message);
  if (o.kernels < 1 || o.kernels > 1 + static_cast<int>(isa::kMaxKernel))
    bad("kernel count " + std::to_string(o.kernels) + " is outside 1..16");
  if (o.safe_z_register && (*o.safe_z_register < 1 || *o.safe_z_register >= periph::kStatusRegister))
    bad("safe-Z register R(" + std::to_string(*o.safe_z_register) + ") is outside R(1)..R(1022)");
  if (p.code.empty()) bad("the program has no code");
  return p;
}

periph::MemoryImage memory_of(const object::Program& p) {
  std::vector<periph::MemorySegment> segments;
  for (const object::Segment& s : p.memory) segments.push_back({s.address, s.words});
  return periph::MemoryImage(std::move(segments));
}

// The option overrides the program's SFZ declaration; SFZ 0 declares none.
std::optional<unsigned> safe_z_register(const object::Program& p, const MachineOptions& o) {
  if (o.safe_z_register) return o.safe_z_register;
  if (p.config.sfz != 0) return p.config.sfz;
  return std::nullopt;
}

}  // namespace

Machine::Machine(object::Program program, periph::SetpointSink& sink, MachineOptions options)
    : program_(validated(std::move(program), options)),
      options_(options),
      code_(program_),
      mmu_(memory_of(program_), static_cast<int>(program_.config.ncr)),
      tmu_(options.kernels),
      dcu_({static_cast<int>(program_.config.dim), static_cast<int32_t>(program_.config.sil)}, sink, options.dcu_block_rows) {
  const object::Config& c = program_.config;
  KernelContext context{code_, mmu_, tmu_, dcu_, c.fpl, c.dim, safe_z_register(program_, options_), c.scz, c.slk, c.sra, c.smt, c.shx,
                        options_.max_steps, options_.before_instruction, options_.cancel, options_.offsets};
  for (int k = 0; k < options_.kernels; ++k) kernels_.push_back(std::make_unique<Kernel>(k, context));
  kernels_[0]->begin_program();
}

Machine::~Machine() {
  tmu_.shutdown();
  for (std::thread& t : threads_)
    if (t.joinable()) t.join();
}

std::optional<StepStatus> Machine::service(int k, uint64_t budget) {
  Kernel& kernel = *kernels_[static_cast<size_t>(k)];
  if (!kernel.in_round()) {
    auto snapshot = tmu_.take_round(k);
    if (!snapshot) return std::nullopt;
    kernel.begin_round(std::move(*snapshot), *code_.block(k));
  }
  if (tmu_.stop_requested(k)) {
    kernel.abandon_round();
    tmu_.end_round(k);
    return StepStatus::kRoundEnded;
  }
  StepStatus s = kernel.run(budget);
  if (s == StepStatus::kRoundEnded) tmu_.end_round(k);
  if (s == StepStatus::kFaulted) tmu_.fail_round(k, {k, kernel.fault()->kind, kernel.fault()->message()});
  return s;
}

StepStatus Machine::step(int k) {
  if (k == 0) return kernels_[0]->run(1);
  return service(k, 1).value_or(StepStatus::kRoundEnded);
}

void Machine::finish_output() { dcu_.finish(mmu_.shared().position(static_cast<int>(program_.config.dim))); }

Machine::Snapshot Machine::save() {
  Snapshot s;
  for (auto& k : kernels_) s.kernels.push_back(k->save());
  s.shared = mmu_.shared().share();
  s.tmu = tmu_.save();
  s.dcu = dcu_.save();
  return s;
}

void Machine::restore(Snapshot& s) {
  for (size_t k = 0; k < kernels_.size(); ++k) kernels_[k]->restore(s.kernels[k]);
  mmu_.shared() = s.shared.share();  // in place: kernel 0 points at it
  tmu_.restore(s.tmu);
  dcu_.restore(s.dcu);
}

RunResult Machine::run() {
  if (started_) throw std::logic_error("Machine::run called twice");
  started_ = true;
  RunResult r = options_.threaded ? run_threaded() : run_serial();
  return r;
}

RunResult Machine::run_serial() {
  constexpr uint64_t kQuantum = 1 << 12;
  auto aux_round = [&] {
    bool progressed = false;
    for (int k = 1; k < kernel_count(); ++k) {
      if (code_.block(k) && service(k, kQuantum)) progressed = true;
    }
    return progressed;
  };
  for (;;) {
    StepStatus s = kernels_[0]->run(kQuantum);
    if (s == StepStatus::kFaulted) break;
    if (s == StepStatus::kHalted) {
      while (tmu_.any_busy()) aux_round();
      break;
    }
    if (!aux_round() && s == StepStatus::kBlocked)
      throw std::logic_error("VM scheduler: kernel 0 is blocked and no auxiliary kernel can run");
  }
  return result();
}

bool Machine::run_round(int k) {
  // Kernel k is touched only between taking the round and handing it back (END k, TER, fault): before and
  // after, another thread may own it. So the loop goes by the returned status, not by k's state.
  auto snapshot = tmu_.take_round(k);
  if (!snapshot) return false;
  kernels_[static_cast<size_t>(k)]->begin_round(std::move(*snapshot), *code_.block(k));  // STA needs a block
  while (service(k, kSlice) == StepStatus::kRunning) continue;
  return true;
}

// A kernel's thread touches its Kernel only inside a round it took, so the master may take one instead.
void Machine::aux_thread(int k) {
  for (;;) {
    tmu_.wait_for_round(k);
    if (tmu_.is_shut_down()) return;
    run_round(k);
  }
}

RunResult Machine::run_threaded() {
  for (int k = 1; k < kernel_count(); ++k)
    if (code_.block(k)) threads_.emplace_back(&Machine::aux_thread, this, k);
  StepStatus s;
  for (;;) {
    uint64_t seen = tmu_.generation();
    s = kernels_[0]->run(uint64_t{1} << 20);
    if (s == StepStatus::kRunning) continue;
    if (s == StepStatus::kBlocked) {
      // Rather than sleep until a kernel's thread wakes up and runs a round it has not yet taken, the master
      // runs that round itself: the hand-off then costs nothing when wake-ups are slow (a busy machine). An
      // auxiliary round never waits for the master, so this cannot deadlock.
      bool helped = false;
      for (int k = 1; k < kernel_count() && !helped; ++k) helped = run_round(k);
      if (!helped) tmu_.wait_change(seen);
      continue;
    }
    break;
  }
  if (s == StepStatus::kHalted)
    for (;;) {
      uint64_t seen = tmu_.generation();
      if (!tmu_.any_busy()) break;
      tmu_.wait_change(seen);
    }
  tmu_.shutdown();
  for (std::thread& t : threads_) t.join();
  threads_.clear();
  return result();
}

RunResult Machine::result() {
  finish_output();
  RunResult r;
  for (const auto& k : kernels_) r.instructions.push_back(k->steps());
  r.setpoints = dcu_.setpoints();
  const Kernel& master = *kernels_[0];
  if (master.fault()) {
    const Kernel& culprit = master.relayed_from() ? *kernels_[static_cast<size_t>(*master.relayed_from())] : master;
    r.fault = culprit.fault() ? culprit.fault() : master.fault();
  } else if (auto pending = tmu_.pending_fault()) {
    r.fault = kernels_[static_cast<size_t>(pending->kernel)]->fault();
  }
  return r;
}

}  // namespace vepro::vm
