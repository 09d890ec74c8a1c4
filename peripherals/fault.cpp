// Names of the fault classes as they appear in fault messages and docs/reference/isa.md.
#include "fault.h"

namespace vepro::periph {

const char* fault_kind_name(FaultKind kind) {
  switch (kind) {
    case FaultKind::kMemory: return "memory";
    case FaultKind::kRegister: return "register";
    case FaultKind::kCurve: return "curve";
    case FaultKind::kOpcode: return "opcode";
    case FaultKind::kStack: return "stack";
    case FaultKind::kDcu: return "dcu";
    case FaultKind::kKernel: return "kernel";
    case FaultKind::kDeadlock: return "deadlock";
    case FaultKind::kStepLimit: return "step limit";
    case FaultKind::kArithmetic: return "arithmetic";
    case FaultKind::kEngine: return "engine";
  }
  return "unknown";
}

}  // namespace vepro::periph
