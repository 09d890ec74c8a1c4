// Before/after snapshots of one kernel around an instruction, rendered as one trace line.
#include "debugger/tracer.h"

#include <cstdio>
#include <stdexcept>

#include "debugger/stepper.h"
#include "isa/isa.h"

namespace vepro::debugger {

uint64_t curve_fingerprint(const periph::Curve& c) {
  uint64_t h = 1469598103934665603ull;
  auto mix = [&h](uint64_t v) { h = (h ^ v) * 1099511628211ull; };
  mix(c.axes());
  mix(c.length());
  for (uint32_t s : c.piece_starts()) mix(s);
  for (int a = 1; a <= periph::kMaxAxis; ++a)
    if (c.has_axis(a))
      for (int32_t v : c.axis(a)) mix(static_cast<uint32_t>(v));
  return h;
}

namespace {

std::string flags_text(uint32_t status) {
  std::string out;
  for (size_t f = 0; f < std::size(isa::kFlagNames); ++f)
    if (status >> f & 1u) out += (out.empty() ? "" : "|") + std::string(isa::kFlagNames[f]);
  return out.empty() ? "-" : out;
}

// Counts the stream and keeps its last setpoint while passing it on.
class TailSink : public periph::SetpointSink {
 public:
  explicit TailSink(periph::SetpointSink& next) : next_(next) {}
  void write(const periph::SetpointBlock& block) override {
    next_.write(block);
    rows_ += block.size();
    if (block.size() > 0) {
      auto row = block.row(block.size() - 1);
      last_.assign(row.begin(), row.end());
    }
  }
  size_t rows() const { return rows_; }
  std::span<const int32_t> last() const { return last_; }

 private:
  periph::SetpointSink& next_;
  size_t rows_ = 0;
  std::vector<int32_t> last_;
};

}  // namespace

std::string curve_summary(const periph::Curve& c) {
  if (c.axes() == 0) return "empty";
  std::string axes;
  for (int a = 1; a <= periph::kMaxAxis; ++a)
    if (c.has_axis(a)) axes += (axes.empty() ? "" : ",") + periph::axis_name(a);
  return axes + " " + std::to_string(c.length()) + " points " + std::to_string(c.piece_count()) +
         (c.piece_count() == 1 ? " piece" : " pieces");
}

Tracer::Snapshot Tracer::take(vm::Machine& machine, int kernel, size_t pc, size_t output_rows) {
  const vm::Kernel& k = machine.kernel(kernel);
  Snapshot s{kernel, pc, {}, {}, machine.plc().word(), output_rows, k.call_stack().size()};
  const periph::RegisterFile& regs = k.registers();
  auto r = regs.r_values(0, periph::kRegisterCount);
  s.r.assign(r.begin(), r.end());
  for (int i = 0; i < regs.curve_count(); ++i) s.curves.push_back(curve_fingerprint(regs.c(i)));
  return s;
}

void Tracer::before(vm::Machine& machine, int kernel, size_t pc, size_t output_rows) {
  before_ = take(machine, kernel, pc, output_rows);
}

std::string Tracer::line(vm::Machine& machine, uint64_t index, size_t output_rows,
                         std::span<const int32_t> last_point) const {
  const Snapshot& b = before_;
  Snapshot a = take(machine, b.kernel, b.pc, output_rows);
  const vm::Code& code = machine.code();
  uint32_t address = code.address(b.pc);
  std::string out = std::to_string(index) + " k" + std::to_string(b.kernel) + " " + hex_address(address);
  if (std::string where = symbols_.where(address); !where.empty()) out += " " + where;
  out += " " + code.text(b.pc) + " ;";
  const size_t changes_start = out.size();
  for (int r = 0; r < periph::kStatusRegister; ++r)
    if (a.r[static_cast<size_t>(r)] != b.r[static_cast<size_t>(r)]) {
      const std::string& name = symbols_.register_name(r);
      out += " " + (name.empty() ? "R(" + std::to_string(r) + ")" : name) + "=" + std::to_string(a.r[static_cast<size_t>(r)]);
    }
  uint32_t sb = static_cast<uint32_t>(b.r[periph::kStatusRegister]), sa = static_cast<uint32_t>(a.r[periph::kStatusRegister]);
  if (sa != sb) out += " S=" + flags_text(sa);
  const periph::RegisterFile& regs = registers_of(machine, b.kernel);
  for (size_t i = 0; i < a.curves.size(); ++i)
    if (i >= b.curves.size() || a.curves[i] != b.curves[i])
      out += " C(" + std::to_string(i) + ")=" + curve_summary(regs.c(static_cast<int>(i)));
  if (a.plc != b.plc) out += " P=" + hex_address(a.plc);
  if (a.output_rows != b.output_rows) {
    out += " out+" + std::to_string(a.output_rows - b.output_rows) + " (";
    for (size_t i = 0; i < last_point.size(); ++i) out += (i ? " " : "") + std::to_string(last_point[i]);
    out += ")";
  }
  if (a.depth != b.depth) out += " depth=" + std::to_string(a.depth);
  const vm::Kernel& k = machine.kernel(b.kernel);
  if (k.fault()) out += " FAULT " + k.fault()->message();
  if (out.size() == changes_start) out.pop_back(), out.pop_back();  // nothing changed: no " ;"
  return out;
}

vm::RunResult run_traced(object::Program program, periph::SetpointSink& sink, vm::MachineOptions options,
                         std::ostream& trace) {
  const object::Program copy = program;
  const Symbols symbols(copy, {});
  TailSink tail(sink);
  Stepper stepper(std::move(program), tail, std::move(options));
  Tracer tracer(symbols);
  uint64_t executed = 0;
  while (!stepper.finished()) {
    bool ran = false;
    for (int k : stepper.order(0)) {
      std::optional<size_t> pc = stepper.upcoming(k);
      if (!pc) continue;
      tracer.before(stepper.machine(), k, *pc, tail.rows());
      if (!stepper.try_step(k)) continue;
      trace << tracer.line(stepper.machine(), ++executed, tail.rows(), tail.last()) << '\n';
      ran = true;
      break;
    }
    if (!ran) throw std::logic_error("debugger schedule: no kernel can run and the program has not ended");
  }
  return stepper.result();
}

}  // namespace vepro::debugger
