// Fuzzes the VM on random code words and memory: every input must end in END or a fault, never a crash.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "isa/isa.h"
#include "vm/machine.h"

namespace {

// GPC and GPB may legitimately make 2^24-point curves: correct, but too slow for a fuzzing iteration.
bool generates_huge_curves(const std::vector<uint32_t>& code) {
  for (size_t w = 0; w < code.size();) {
    auto in = vepro::isa::decode(code, w);
    if (!in) return false;
    if (in->op == vepro::isa::Op::GPC_CVVV || in->op == vepro::isa::Op::GPB_CCVV) return true;
    w += in->size();
  }
  return false;
}

class Discard : public vepro::periph::SetpointSink {
 public:
  void write(const vepro::periph::SetpointBlock&) override {}
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 8) return 0;
  // First 4 words: the memory image (16 bytes at address 0); the rest: the code at 0x100.
  vepro::object::Program p;
  p.config.ncr = 8;
  p.config.sil = 1u << 24;  // a segment of any length is at most 256 setpoints: no billion-step OUT
  p.memory.push_back({0, std::vector<uint32_t>(4)});
  std::memcpy(p.memory[0].words.data(), data, std::min<size_t>(size, 16));
  p.code_origin = p.entry = 0x100;
  for (size_t i = 16; i + 4 <= size; i += 4) {
    uint32_t w;
    std::memcpy(&w, data + i, 4);
    p.code.push_back(w);
  }
  if (p.code.empty() || generates_huge_curves(p.code)) return 0;
  p.blocks.push_back({1, 0x100});
  Discard sink;
  vepro::vm::MachineOptions options;
  options.threaded = false;
  options.max_steps = 2000;
  options.kernels = 2;
  vepro::vm::Machine machine(p, sink, options);
  machine.run();
  return 0;
}
