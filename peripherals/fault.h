// The machine's fault classes and the exception peripherals raise; the VM turns it into a located Fault value.
#pragma once

#include <stdexcept>
#include <string>

namespace vepro::periph {

enum class FaultKind {
  kMemory,      // memory address outside the image or not word aligned
  kRegister,    // R or C index outside the register file, or a write to the read-only S
  kCurve,       // curve element, axis or piece out of range, or axes that disagree
  kOpcode,      // a code word that does not decode
  kStack,       // JSR/RTS call stack overflow or underflow
  kDcu,         // an auxiliary kernel touching the DCU (OUT, PLC, EVE)
  kKernel,      // misuse of STA/TER/WAI/TIC/END k, or a K-qualified read that is not allowed
  kDeadlock,    // WAI on a kernel that can never TIC
  kStepLimit,   // the step limit was reached
  kArithmetic,  // a value that does not fit where it must go (beyond OF's wrap-around rule)
  kEngine,      // the ΔY10 or AMOBS engine refused its input
};

const char* fault_kind_name(FaultKind kind);

// Thrown by bounds checks deep inside an instruction; caught at the instruction boundary by the kernel.
class FaultError : public std::runtime_error {
 public:
  FaultError(FaultKind kind, const std::string& what) : std::runtime_error(what), kind_(kind) {}
  FaultKind kind() const { return kind_; }

 private:
  FaultKind kind_;
};

[[noreturn]] inline void fault(FaultKind kind, const std::string& what) { throw FaultError(kind, what); }

}  // namespace vepro::periph
