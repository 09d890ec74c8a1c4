// GCO results kept for reuse: a job's planner computes its passes' offsets, and the VM running the job gets the
// same curves back instead of computing them again.
#pragma once

#include <cstdint>
#include <map>
#include <mutex>
#include <unordered_map>
#include <vector>

#include "peripherals/curve.h"

namespace vepro::vm {

class OffsetMemo {
 public:
  // vm::offset_curves(base, radius), computed once per distinct (base, radius). A fault (thrown by
  // offset_curves) is not kept: the next call computes it again and faults the same way. Thread-safe.
  periph::Curve offset(const periph::Curve& base, int32_t radius);

  uint64_t hits() const;
  uint64_t misses() const;

 private:
  struct Base {
    periph::Curve curve;
    std::map<int32_t, periph::Curve> offsets;  // by radius
  };
  mutable std::mutex mutex_;
  std::unordered_map<uint64_t, std::vector<Base>> bases_;  // by fingerprint; equal fingerprints compared whole
  uint64_t hits_ = 0, misses_ = 0;
};

}  // namespace vepro::vm
