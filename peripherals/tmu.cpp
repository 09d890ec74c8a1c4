// Round state machine of the auxiliary kernels; every transition happens under one mutex.
#include "tmu.h"

namespace vepro::periph {

namespace {
std::string kernel_name(int k) { return "kernel " + std::to_string(k); }
}  // namespace

Tmu::Tmu(int kernel_count) {
  if (kernel_count < 1 || kernel_count > kMaxKernels)
    throw std::invalid_argument("kernel count " + std::to_string(kernel_count) + " is outside 1.." +
                                std::to_string(kMaxKernels));
  slots_.resize(static_cast<size_t>(kernel_count));
  stop_ = std::vector<std::atomic<bool>>(static_cast<size_t>(kernel_count));
  round_waiting_ = std::vector<std::condition_variable>(static_cast<size_t>(kernel_count));
}

namespace {
std::optional<RegisterFile> shared(std::optional<RegisterFile>& file) {
  return file ? std::optional<RegisterFile>(file->share()) : std::nullopt;
}
}  // namespace

// Register files are shared (copy on write), so that neither side's later writes reach the other.
Tmu::Snapshot Tmu::save() {
  std::lock_guard lock(mutex_);
  Snapshot s;
  for (Slot& slot : slots_) {
    s.slots.push_back(slot);
    s.slots.back().pending_start = shared(slot.pending_start);
    s.slots.back().published = shared(slot.published);
  }
  s.generation = generation_;
  for (const std::atomic<bool>& stop : stop_) s.stop.push_back(stop.load());
  return s;
}

void Tmu::restore(Snapshot& s) {
  std::lock_guard lock(mutex_);
  for (size_t k = 0; k < slots_.size(); ++k) {
    slots_[k] = s.slots[k];
    slots_[k].pending_start = shared(s.slots[k].pending_start);
    slots_[k].published = shared(s.slots[k].published);
    stop_[k] = s.stop[k];
  }
  generation_ = s.generation;
}

const Tmu::Slot& Tmu::slot(int k) const { return slots_[static_cast<size_t>(k)]; }
Tmu::Slot& Tmu::slot(int k) { return slots_[static_cast<size_t>(k)]; }

void Tmu::changed_by_kernel() {
  ++generation_;
  master_wakes_.notify_one();  // only the master sleeps in wait_change
}

uint64_t Tmu::generation() const {
  std::lock_guard lock(mutex_);
  return generation_;
}

void Tmu::wait_change(uint64_t seen) {
  std::unique_lock lock(mutex_);
  master_wakes_.wait(lock, [&] { return generation_ != seen || shutdown_; });
}

void Tmu::wait_for_round(int k) {
  std::unique_lock lock(mutex_);
  round_waiting_[static_cast<size_t>(k)].wait(lock, [&] { return slot(k).pending_start || shutdown_; });
}

void Tmu::check_mask(uint32_t mask, const char* command) const {
  if (mask == 0) fault(FaultKind::kKernel, std::string(command) + " with an empty kernel mask");
  uint32_t allowed = kernel_count() >= kMaxKernels ? 0xFFFFFFFFu : (1u << (kernel_count() - 1)) - 1;
  if (mask & ~allowed)
    fault(FaultKind::kKernel, std::string(command) + " mask " + std::to_string(mask) + " names a kernel beyond " +
                                  std::to_string(kernel_count() - 1) + " (the machine has " +
                                  std::to_string(kernel_count()) + (kernel_count() == 1 ? " kernel)" : " kernels)"));
}

bool Tmu::busy(int k) const {
  std::lock_guard lock(mutex_);
  return slot(k).running || slot(k).pending_start.has_value();
}

bool Tmu::any_busy() const {
  std::lock_guard lock(mutex_);
  for (const Slot& s : slots_)
    if (s.running || s.pending_start) return true;
  return false;
}

void Tmu::start(int k, RegisterFile snapshot) {
  std::lock_guard lock(mutex_);
  Slot& s = slot(k);
  if (s.fault) {
    KernelFault f = *s.fault;
    s.fault.reset();
    throw RelayedFault(f);
  }
  s.pending_start = std::move(snapshot);
  s.live = true;
  s.ticked = s.waited = s.terminated = false;
  ++s.rounds;
  stop_[static_cast<size_t>(k)] = false;
  s.published.reset();
  changed_by_master();
  round_waiting_[static_cast<size_t>(k)].notify_one();
}

Tmu::WaitState Tmu::check_wait(uint32_t mask) const {
  std::lock_guard lock(mutex_);
  WaitState state = WaitState::kReady;
  for (int k = 1; k < kernel_count(); ++k) {
    if (!(mask >> (k - 1) & 1u)) continue;
    const Slot& s = slot(k);
    if (s.fault) throw RelayedFault(*s.fault);
    if (s.ticked && !s.terminated) continue;
    if (s.terminated) fault(FaultKind::kDeadlock, "WAI for " + kernel_name(k) + ", which TER terminated: it can never TIC");
    if (s.rounds == 0) fault(FaultKind::kDeadlock, "WAI for " + kernel_name(k) + ", which no STA started: it can never TIC");
    if (!s.live)
      fault(FaultKind::kDeadlock, "WAI for " + kernel_name(k) + ", which ended its round (END " + std::to_string(k) +
                                      ") without TIC");
    state = WaitState::kPending;
  }
  return state;
}

void Tmu::mark_waited(uint32_t mask) {
  std::lock_guard lock(mutex_);
  for (int k = 1; k < kernel_count(); ++k)
    if (mask >> (k - 1) & 1u) slot(k).waited = true;
}

uint32_t Tmu::unwaited_mask() const {
  std::lock_guard lock(mutex_);
  uint32_t mask = 0;
  for (int k = 1; k < kernel_count(); ++k)
    if (slot(k).rounds > 0 && !slot(k).waited && !slot(k).terminated) mask |= 1u << (k - 1);
  return mask;
}

void Tmu::terminate(uint32_t mask) {
  std::lock_guard lock(mutex_);
  for (int k = 1; k < kernel_count(); ++k) {
    if (!(mask >> (k - 1) & 1u)) continue;
    Slot& s = slot(k);
    if (!s.live) continue;
    s.terminated = true;
    s.live = s.waited = false;
    s.published.reset();
    stop_[static_cast<size_t>(k)] = true;
    if (s.pending_start) s.pending_start.reset(), s.running = false;
  }
  changed_by_master();
}

const RegisterFile& Tmu::published(int k) const {
  std::lock_guard lock(mutex_);
  if (k < 1 || k >= kernel_count())
    fault(FaultKind::kKernel, "K" + std::to_string(k) + " names no auxiliary kernel (the machine has " +
                                  std::to_string(kernel_count()) + (kernel_count() == 1 ? " kernel)" : " kernels)"));
  const Slot& s = slot(k);
  if (!s.waited || !s.published)
    fault(FaultKind::kKernel, "K" + std::to_string(k) + " registers read before WAI for " + kernel_name(k) +
                                  " in its current round");
  return *s.published;
}

std::optional<KernelFault> Tmu::pending_fault() const {
  std::lock_guard lock(mutex_);
  for (const Slot& s : slots_)
    if (s.fault) return s.fault;
  return std::nullopt;
}

std::optional<RegisterFile> Tmu::take_round(int k) {
  std::lock_guard lock(mutex_);
  Slot& s = slot(k);
  if (!s.pending_start) return std::nullopt;
  std::optional<RegisterFile> snapshot = std::move(s.pending_start);
  s.pending_start.reset();
  s.running = true;
  return snapshot;
}

bool Tmu::has_round(int k) const {
  std::lock_guard lock(mutex_);
  return slot(k).pending_start.has_value();
}

void Tmu::tic(int k, RegisterFile published) {
  std::lock_guard lock(mutex_);
  Slot& s = slot(k);
  if (s.terminated) return;  // the master no longer listens to this round
  if (s.ticked) fault(FaultKind::kKernel, kernel_name(k) + " TICs twice in one round");
  s.ticked = true;
  s.published = std::move(published);
  changed_by_kernel();
}

void Tmu::end_round(int k) {
  std::lock_guard lock(mutex_);
  Slot& s = slot(k);
  s.running = s.live = false;
  changed_by_kernel();
}

void Tmu::fail_round(int k, KernelFault f) {
  std::lock_guard lock(mutex_);
  Slot& s = slot(k);
  if (!s.terminated) s.fault = std::move(f);
  s.running = s.live = false;
  changed_by_kernel();
}

bool Tmu::stop_requested(int k) const {
  return stop_[static_cast<size_t>(k)].load(std::memory_order_relaxed) || shutdown_.load(std::memory_order_relaxed);
}

void Tmu::shutdown() {
  std::lock_guard lock(mutex_);
  shutdown_ = true;
  ++generation_;
  master_wakes_.notify_all();
  for (std::condition_variable& cv : round_waiting_) cv.notify_all();
}

bool Tmu::is_shut_down() const { return shutdown_; }

}  // namespace vepro::periph
