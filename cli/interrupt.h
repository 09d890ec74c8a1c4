// SIGINT and SIGTERM for the commands that write long outputs: the signal only raises a flag, the command stops
// at a row boundary, flushes what it wrote, says how far it got and exits 128 + the signal (130, 143).
#pragma once

#include <atomic>
#include <csignal>
#include <string>

namespace vepro::cli {

// Raised by the handler, or by a command's own output limit (request_stop); vm::MachineOptions::cancel points at
// it, so the VM stops at its next slice even in a loop that writes nothing.
inline std::atomic<bool> stop_requested{false};
inline std::atomic<int> interrupt_signal{0};  // 0 while no signal came

// Installs the handlers (until the process ends). Lock-free atomics are all a handler may touch.
inline void catch_interrupts() {
  static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free);
  struct sigaction action {};
  action.sa_handler = [](int signal) {
    interrupt_signal.store(signal, std::memory_order_relaxed);
    stop_requested.store(true, std::memory_order_relaxed);
  };
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;  // a write in progress completes, so the row it carries stays whole
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

inline void request_stop() { stop_requested.store(true, std::memory_order_relaxed); }

// Whether SIGINT or SIGTERM came.
inline bool interrupted() { return interrupt_signal.load(std::memory_order_relaxed) != 0; }

// 130 for SIGINT, 143 for SIGTERM, as shells report a process the signal ended.
inline int interrupt_exit_code() { return 128 + interrupt_signal.load(std::memory_order_relaxed); }

inline std::string interrupt_name() { return interrupt_signal.load(std::memory_order_relaxed) == SIGTERM ? "SIGTERM" : "SIGINT"; }

}  // namespace vepro::cli
