// Instruction semantics (docs/reference/isa.md): one exec_<ID> per row of isa/instructions.def.
#include "kernel.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "dy10/dy10.h"
#include "vm/vector_unit.h"

namespace vepro::vm {

using isa::Mode;
using isa::Op;
using periph::Curve;
using periph::Flag;
using periph::FaultError;

std::string Fault::message() const {
  std::string where = "kernel " + std::to_string(kernel) + " at " + [](uint32_t a) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "0x%X", a);
    return std::string(buf);
  }(pc);
  if (!source.empty()) where += " (" + source + ")";
  return where + " `" + instruction + "`: " + periph::fault_kind_name(kind) + ": " + what;
}

Kernel::Kernel(int id, const KernelContext& context) : id_(id), ctx_(context) {
  if (id == 0) regs_ = &ctx_.mmu.shared();
}

void Kernel::begin_program() {
  progress_.pc = ctx_.code.entry();
  progress_.stack.clear();
  progress_.fault.reset();
}

void Kernel::begin_round(periph::RegisterFile snapshot, size_t block_entry) {
  master_ = std::move(snapshot);
  own_ = master_->share();
  own_->clear_c(0);  // C(0) and C(1) are each kernel's own: a round starts with them empty
  if (own_->curve_count() > 1) own_->clear_c(1);
  regs_ = &*own_;
  progress_.pc = block_entry;
  progress_.stack.clear();
  progress_.fault.reset();
  progress_.in_round = true;
}

namespace {
std::optional<periph::RegisterFile> shared(std::optional<periph::RegisterFile>& file) {
  return file ? std::optional<periph::RegisterFile>(file->share()) : std::nullopt;
}
}  // namespace

Kernel::Snapshot Kernel::save() {
  return Snapshot{shared(own_), shared(master_), progress_};
}

void Kernel::restore(Snapshot& s) {
  own_ = shared(s.own);
  master_ = shared(s.master);
  if (id_ != 0) regs_ = own_ ? &*own_ : nullptr;
  progress_ = s.progress;
}

void Kernel::fail(FaultKind kind, const std::string& what) const { throw FaultError(kind, what); }

StepStatus Kernel::run(uint64_t budget) {
  const Code& code = ctx_.code;
  try {
    if (ctx_.cancel && ctx_.cancel->load(std::memory_order_relaxed)) fail(FaultKind::kStepLimit, "the run was cancelled");
    if (ctx_.max_steps) {
      if (progress_.steps >= ctx_.max_steps)
        fail(FaultKind::kStepLimit, "the step limit of " + std::to_string(ctx_.max_steps) + " instructions is reached");
      budget = std::min(budget, ctx_.max_steps - progress_.steps);
    }
    for (uint64_t n = 0; n < budget; ++n) {
      if (progress_.pc >= code.size()) fail(FaultKind::kOpcode, "execution ran past the end of the code");
      if (ctx_.before_instruction) ctx_.before_instruction(id_, progress_.pc);
      switch (dispatch(code[progress_.pc])) {
        case Flow::kNext: ++progress_.pc, ++progress_.steps; break;
        case Flow::kJumped: ++progress_.steps; break;
        case Flow::kBlock: return StepStatus::kBlocked;
        case Flow::kHalt: ++progress_.steps; return StepStatus::kHalted;
        case Flow::kEndRound: ++progress_.steps, progress_.in_round = false; return StepStatus::kRoundEnded;
      }
    }
    return StepStatus::kRunning;
  } catch (const FaultError& e) {
    if (auto* relayed = dynamic_cast<const periph::RelayedFault*>(&e)) progress_.relayed_from = relayed->kernel();
    progress_.fault = Fault{e.kind(), id_, code.address(progress_.pc), code.text(progress_.pc), code.source(progress_.pc), e.what()};
    progress_.in_round = false;
    return StepStatus::kFaulted;
  }
}

Kernel::Flow Kernel::dispatch(const Slot& slot) {
  if (slot.bad) fail(FaultKind::kOpcode, "the code word does not decode: " + *slot.bad);
  switch (slot.in.op) {
#define X(id, mnemonic, shape, summary) \
  case Op::id:                          \
    return exec_##id(slot.in);
#include "isa/instructions.def"
#undef X
  }
  fail(FaultKind::kOpcode, "opcode outside the table");
}

// ---------------------------------------------------------------- operands

int32_t Kernel::value(const isa::Operand& op) const {
  switch (op.mode) {
    case Mode::immediate: return op.value();
    case Mode::reg: return regs_->r(static_cast<int>(op.word));
    case Mode::memory: return static_cast<int32_t>(ctx_.mmu.memory().word(op.word));
    default: fail(FaultKind::kOpcode, "operand is not a value");
  }
}

int32_t Kernel::index_value(const isa::Operand& op) const {
  int32_t v = value(op);
  if (v < 0) fail(FaultKind::kCurve, "index " + std::to_string(v) + " is negative");
  return v;
}

const Curve& Kernel::source(const isa::Operand& op) const {
  isa::CurveRef ref = op.curve_ref();
  int index = static_cast<int>(ref.index);
  if (ref.kernel < 0 || ref.kernel == id_) return regs_->c(index);
  if (ref.kernel == 0) return master_->c(index);  // the master's registers as they were at STA
  if (id_ != 0)
    fail(FaultKind::kKernel, "kernel " + std::to_string(id_) + " may read K0.C (the master's) but not K" +
                                 std::to_string(ref.kernel) + ".C");
  return ctx_.tmu.published(ref.kernel).c(index);
}

unsigned Kernel::target(const isa::Operand& op) const {
  isa::CurveRef ref = op.curve_ref();
  if (ref.kernel >= 0) fail(FaultKind::kKernel, "K" + std::to_string(ref.kernel) + ".C registers cannot be written");
  regs_->c(static_cast<int>(ref.index));  // bounds check
  return ref.index;
}

namespace {
// The axis of a one-axis curve; a whole register with several axes is ambiguous.
int sole_axis(const Curve& c) {
  if (c.dimension() != 1)
    periph::fault(FaultKind::kCurve, "the curve has " + std::to_string(c.dimension()) + " axes: name one, as C(i.n)");
  return std::countr_zero(c.axes());
}
}  // namespace

std::span<const int32_t> Kernel::source_axis(const isa::Operand& op) const {
  const Curve& c = source(op);
  unsigned axis = op.curve_ref().axis;
  return c.axis(axis != 0 ? static_cast<int>(axis) : sole_axis(c));
}

Curve Kernel::operand_curve(const isa::Operand& op) const {
  const Curve& c = source(op);
  unsigned axis = op.curve_ref().axis;
  if (axis == 0) return c;
  Curve one;
  one.set_axis(static_cast<int>(axis), std::vector<int32_t>(c.axis(static_cast<int>(axis)).begin(),
                                                             c.axis(static_cast<int>(axis)).end()),
               c.piece_starts());
  return one;
}

void Kernel::write_axis(unsigned reg, unsigned axis, std::vector<int32_t> values, std::vector<uint32_t> starts) {
  regs_->edit_c(static_cast<int>(reg)).set_axis(static_cast<int>(axis == 0 ? 1 : axis), std::move(values),
                                                std::move(starts));
}

void Kernel::write_result(const isa::Operand& named, Curve result) {
  unsigned axis = named.curve_ref().axis;
  if (axis == 0) return regs_->set_c(0, std::move(result));
  auto values = result.axis(static_cast<int>(axis));
  write_axis(0, axis, std::vector<int32_t>(values.begin(), values.end()), result.piece_starts());
}

void Kernel::store_r(const isa::Operand& reg, int64_t v) {
  regs_->set_flag(Flag::OF, v > std::numeric_limits<int32_t>::max());
  regs_->set_flag(Flag::UF, v < std::numeric_limits<int32_t>::min());
  regs_->set_r(static_cast<int>(reg.word), static_cast<int32_t>(static_cast<uint32_t>(v)));
}

void Kernel::master_only(const char* command) const {
  if (id_ != 0) fail(FaultKind::kKernel, std::string(command) + " is for kernel 0 only");
}

void Kernel::dcu_only(const char* command) const {
  if (id_ != 0) fail(FaultKind::kDcu, std::string(command) + " drives the DCU, which only kernel 0 may do");
}

periph::Motion Kernel::motion() const {
  periph::Motion m;
  m.interpolate = regs_->flag(Flag::LI);
  m.output = regs_->flag(Flag::OE);
  if (ctx_.safe_z_register) m.safe_z = regs_->r(static_cast<int>(*ctx_.safe_z_register));
  if (ctx_.clearance_register) {
    m.clearance_z = regs_->r(static_cast<int>(ctx_.clearance_register));
    if (ctx_.link_register) m.link_limit = regs_->r(static_cast<int>(ctx_.link_register));
    if (ctx_.ramp_register) m.ramp_per_mille = regs_->r(static_cast<int>(ctx_.ramp_register));
    if (ctx_.material_register) m.material_z = regs_->r(static_cast<int>(ctx_.material_register));
    if (ctx_.helix_register) m.helix_radius = regs_->r(static_cast<int>(ctx_.helix_register));
  }
  return m;
}

void Kernel::output(const Curve& curve, const isa::Operand& named) {
  int dim = static_cast<int>(ctx_.dim);
  std::span<int32_t> position = regs_->position(dim);
  int owner = named.curve_ref().kernel;
  if (owner <= 0) {
    if (curve.axes() == 0)
      ctx_.dcu.move_to(position, motion());
    else
      ctx_.dcu.out(curve, position, motion());
    return;
  }
  // Kk.C(i): kernel k computed the curve at its own position registers (its Y in Table 5-5); the master's
  // registers take only the axes the curve moved.
  std::array<int32_t, periph::kMaxAxis> theirs{};
  auto published = ctx_.tmu.published(owner).r_values(1, dim);
  std::copy(published.begin(), published.end(), theirs.begin());
  std::span<int32_t> fill(theirs.data(), static_cast<size_t>(dim));
  if (curve.axes() == 0) return ctx_.dcu.move_to(fill, motion());
  ctx_.dcu.out(curve, fill, motion());
  for (int a = 1; a <= dim; ++a)
    if (curve.has_axis(a)) position[a - 1] = fill[a - 1];
}

Kernel::Flow Kernel::jump_if(bool condition, const Slot& slot) {
  if (!condition) return Flow::kNext;
  if (slot.target == kNoTarget)
    fail(FaultKind::kOpcode, "branch target is not an instruction of the code");
  progress_.pc = slot.target;
  return Flow::kJumped;
}

// ---------------------------------------------------------------- kernel commands

Kernel::Flow Kernel::exec_STA_N(const isa::Instruction& in) {
  master_only("STA");
  uint32_t mask = in.operands[0].word;
  ctx_.tmu.check_mask(mask, "STA");
  for (int k = 1; k < ctx_.tmu.kernel_count(); ++k)
    if ((mask >> (k - 1) & 1u) && !ctx_.code.block(k))
      fail(FaultKind::kKernel, "STA starts kernel " + std::to_string(k) + ", which has no BGN " + std::to_string(k) + " block");
  // All or nothing: a kernel still finishing its previous round delays the whole STA.
  for (int k = 1; k < ctx_.tmu.kernel_count(); ++k)
    if ((mask >> (k - 1) & 1u) && ctx_.tmu.busy(k)) return Flow::kBlock;
  for (int k = 1; k < ctx_.tmu.kernel_count(); ++k)
    if (mask >> (k - 1) & 1u) ctx_.tmu.start(k, ctx_.mmu.snapshot());
  return Flow::kNext;
}

Kernel::Flow Kernel::exec_TER_N(const isa::Instruction& in) {
  master_only("TER");
  ctx_.tmu.check_mask(in.operands[0].word, "TER");
  ctx_.tmu.terminate(in.operands[0].word);
  return Flow::kNext;
}

Kernel::Flow Kernel::exec_WAI_N(const isa::Instruction& in) {
  master_only("WAI");
  uint32_t mask = in.count ? in.operands[0].word : ctx_.tmu.unwaited_mask();
  if (mask == 0) return Flow::kNext;
  ctx_.tmu.check_mask(mask, "WAI");
  if (ctx_.tmu.check_wait(mask) == periph::Tmu::WaitState::kPending) return Flow::kBlock;
  ctx_.tmu.mark_waited(mask);
  return Flow::kNext;
}

Kernel::Flow Kernel::exec_TIC_N(const isa::Instruction& in) {
  if (id_ == 0) fail(FaultKind::kKernel, "TIC is for auxiliary kernels; kernel 0 is the one they signal");
  if (in.count && in.operands[0].value() != id_)
    fail(FaultKind::kKernel, "TIC " + std::to_string(in.operands[0].value()) + " executed by kernel " + std::to_string(id_));
  ctx_.tmu.tic(id_, regs_->share());
  return Flow::kNext;
}

Kernel::Flow Kernel::exec_END_N(const isa::Instruction& in) {
  if (in.operands[0].value() != id_)
    fail(FaultKind::kKernel, "END " + std::to_string(in.operands[0].value()) + " reached by kernel " + std::to_string(id_) +
                                 (id_ == 0 ? " (the master ran into a kernel block: is END missing?)" : ""));
  return Flow::kEndRound;
}

// ---------------------------------------------------------------- compare, test, branch

Kernel::Flow Kernel::exec_CMP_RV(const isa::Instruction& in) {
  regs_->set_compare(int64_t{value(in.operands[0])} - value(in.operands[1]));
  return Flow::kNext;
}

Kernel::Flow Kernel::exec_CMP_RCI(const isa::Instruction& in) {
  auto values = source_axis(in.operands[1]);
  size_t i = static_cast<size_t>(index_value(in.operands[2]));
  if (i >= values.size())
    fail(FaultKind::kCurve, "element " + std::to_string(i) + " of a curve of length " + std::to_string(values.size()));
  regs_->set_compare(int64_t{value(in.operands[0])} - values[i]);
  return Flow::kNext;
}

Kernel::Flow Kernel::exec_BIT_RI(const isa::Instruction& in) {
  int32_t b = value(in.operands[1]);
  if (b < 0 || b > 31) fail(FaultKind::kRegister, "bit number " + std::to_string(b) + " is outside 0..31");
  regs_->set_flag(Flag::ZF, (static_cast<uint32_t>(value(in.operands[0])) >> b) & 1u);
  return Flow::kNext;
}

#define VEPRO_BRANCH(ID, CONDITION)                                   \
  Kernel::Flow Kernel::exec_##ID(const isa::Instruction&) {           \
    return jump_if(CONDITION, ctx_.code[progress_.pc]);              \
  }
VEPRO_BRANCH(BEQ_L, regs_->flag(Flag::ZF))
VEPRO_BRANCH(BNE_L, !regs_->flag(Flag::ZF))
VEPRO_BRANCH(BGT_L, regs_->flag(Flag::GT))
VEPRO_BRANCH(BGE_L, regs_->flag(Flag::GT) || regs_->flag(Flag::ZF))
VEPRO_BRANCH(BLT_L, regs_->flag(Flag::LT))
VEPRO_BRANCH(BLE_L, regs_->flag(Flag::LT) || regs_->flag(Flag::ZF))
VEPRO_BRANCH(BOF_L, regs_->flag(Flag::OF))
VEPRO_BRANCH(BUF_L, regs_->flag(Flag::UF))
VEPRO_BRANCH(BER_L, regs_->flag(Flag::EF))
VEPRO_BRANCH(JMP_L, true)
#undef VEPRO_BRANCH

Kernel::Flow Kernel::exec_JSR_L(const isa::Instruction&) {
  if (progress_.stack.size() >= kMaxCallDepth)
    fail(FaultKind::kStack, "JSR nests deeper than " + std::to_string(kMaxCallDepth) + " calls (stack overflow)");
  progress_.stack.push_back(progress_.pc + 1);
  return jump_if(true, ctx_.code[progress_.pc]);
}

Kernel::Flow Kernel::exec_RTS(const isa::Instruction&) {
  if (progress_.stack.empty()) fail(FaultKind::kStack, "RTS with an empty call stack (stack underflow)");
  progress_.pc = progress_.stack.back();
  progress_.stack.pop_back();
  return Flow::kJumped;
}

Kernel::Flow Kernel::exec_END(const isa::Instruction&) {
  if (id_ != 0)
    fail(FaultKind::kKernel, "kernel " + std::to_string(id_) + " reached the program's END: its block must end with END " +
                                 std::to_string(id_));
  return Flow::kHalt;
}

// ---------------------------------------------------------------- registers, arithmetic, flags

Kernel::Flow Kernel::exec_MOV_RV(const isa::Instruction& in) {
  regs_->set_r(static_cast<int>(in.operands[0].word), value(in.operands[1]));
  return Flow::kNext;
}

Kernel::Flow Kernel::exec_MOV_RCI(const isa::Instruction& in) {
  auto values = source_axis(in.operands[1]);
  size_t i = static_cast<size_t>(index_value(in.operands[2]));
  if (i >= values.size())
    fail(FaultKind::kCurve, "element " + std::to_string(i) + " of a curve of length " + std::to_string(values.size()));
  regs_->set_r(static_cast<int>(in.operands[0].word), values[i]);
  return Flow::kNext;
}

namespace {
// Bit b of a curve axis is bit b % 32 of element b / 32.
void check_bits(std::span<const int32_t> values, int64_t first, int64_t last, const char* command) {
  if (first > last || last - first >= 32 || first < 0)
    fault(FaultKind::kCurve, std::string(command) + " bit range " + std::to_string(first) + ".." + std::to_string(last) +
                                 " is not 1..32 bits");
  if (static_cast<uint64_t>(last / 32) >= values.size())
    fault(FaultKind::kCurve, std::string(command) + " bit " + std::to_string(last) + " is beyond the curve's " +
                                 std::to_string(values.size()) + " elements");
}
}  // namespace

Kernel::Flow Kernel::exec_MOV_RCII(const isa::Instruction& in) {
  auto values = source_axis(in.operands[1]);
  int64_t first = index_value(in.operands[2]), last = index_value(in.operands[3]);
  check_bits(values, first, last, "MOV");
  uint32_t r = 0;
  for (int64_t b = first; b <= last; ++b)
    r |= ((static_cast<uint32_t>(values[static_cast<size_t>(b / 32)]) >> (b % 32)) & 1u) << (b - first);
  regs_->set_r(static_cast<int>(in.operands[0].word), static_cast<int32_t>(r));
  return Flow::kNext;
}

Kernel::Flow Kernel::exec_CLC_R(const isa::Instruction& in) {
  regs_->set_r(static_cast<int>(in.operands[0].word), 0);
  return Flow::kNext;
}

Kernel::Flow Kernel::exec_CLC_F(const isa::Instruction& in) {
  regs_->set_flag(static_cast<Flag>(in.operands[0].word), false);
  return Flow::kNext;
}

Kernel::Flow Kernel::exec_CLC_C(const isa::Instruction& in) {
  unsigned reg = target(in.operands[0]);
  unsigned axis = in.operands[0].curve_ref().axis;
  if (axis == 0)
    regs_->clear_c(static_cast<int>(reg));
  else
    regs_->edit_c(static_cast<int>(reg)).remove_axis(static_cast<int>(axis));
  return Flow::kNext;
}

Kernel::Flow Kernel::exec_CLC_ALL(const isa::Instruction&) {
  for (int i = 0; i < regs_->curve_count(); ++i) regs_->clear_c(i);
  return Flow::kNext;
}

Kernel::Flow Kernel::exec_ADD_RV(const isa::Instruction& in) {
  store_r(in.operands[0], int64_t{value(in.operands[0])} + value(in.operands[1]));
  return Flow::kNext;
}

namespace {
// Fixed point with `fpl` fraction bits, rounded to nearest (halves upwards).
int64_t fixed_multiply(int64_t a, int64_t b, uint32_t fpl) {
  int64_t p = a * b;
  return fpl == 0 ? p : (p + (int64_t{1} << (fpl - 1))) >> fpl;
}
}  // namespace

Kernel::Flow Kernel::exec_MUL_RV(const isa::Instruction& in) {
  store_r(in.operands[0], fixed_multiply(value(in.operands[0]), value(in.operands[1]), ctx_.fpl));
  return Flow::kNext;
}

Kernel::Flow Kernel::exec_SGN_R(const isa::Instruction& in) {
  regs_->set_compare(value(in.operands[0]));
  return Flow::kNext;
}

Kernel::Flow Kernel::exec_NEG_R(const isa::Instruction& in) {
  store_r(in.operands[0], -int64_t{value(in.operands[0])});
  return Flow::kNext;
}

Kernel::Flow Kernel::exec_ABS_R(const isa::Instruction& in) {
  int64_t v = value(in.operands[0]);
  store_r(in.operands[0], v < 0 ? -v : v);
  return Flow::kNext;
}

Kernel::Flow Kernel::exec_DEC_R(const isa::Instruction& in) {
  store_r(in.operands[0], int64_t{value(in.operands[0])} - 1);
  return Flow::kNext;
}

Kernel::Flow Kernel::exec_INC_R(const isa::Instruction& in) {
  store_r(in.operands[0], int64_t{value(in.operands[0])} + 1);
  return Flow::kNext;
}

#define VEPRO_FLAG(ID, FLAG, ON)                             \
  Kernel::Flow Kernel::exec_##ID(const isa::Instruction&) {  \
    regs_->set_flag(Flag::FLAG, ON);                         \
    return Flow::kNext;                                      \
  }
VEPRO_FLAG(SLI, LI, true)
VEPRO_FLAG(CLI, LI, false)
VEPRO_FLAG(CEF, EF, false)
VEPRO_FLAG(SOE, OE, true)
VEPRO_FLAG(COE, OE, false)
#undef VEPRO_FLAG

// ---------------------------------------------------------------- vector operations

Kernel::Flow Kernel::exec_MOV_CMII(const isa::Instruction& in) {
  unsigned reg = target(in.operands[0]);
  int64_t base = in.operands[1].word;
  int64_t start = index_value(in.operands[2]), end = index_value(in.operands[3]);
  bool reversed = start > end;
  auto words = ctx_.mmu.memory().words(base + std::min(start, end), base + std::max(start, end));
  periph::SplitWords split = periph::split_pieces(words, reversed);
  write_axis(reg, in.operands[0].curve_ref().axis, std::move(split.values), std::move(split.piece_starts));
  return Flow::kNext;
}

Kernel::Flow Kernel::exec_MOV_CCII(const isa::Instruction& in) {
  unsigned reg = target(in.operands[0]);
  unsigned dst_axis = in.operands[0].curve_ref().axis;
  const isa::Operand& src = in.operands[1];
  unsigned src_axis = src.curve_ref().axis;
  bool whole = in.count == 2;
  if (dst_axis == 0 && src_axis == 0 && whole && src.curve_ref().kernel < 0) {
    regs_->share_c(static_cast<int>(reg), static_cast<int>(src.curve_ref().index));
    return Flow::kNext;
  }
  Curve picked = operand_curve(src);
  if (!whole) {
    size_t first = static_cast<size_t>(index_value(in.operands[2]));
    size_t last = in.count > 3 ? static_cast<size_t>(index_value(in.operands[3])) : picked.length() - 1;
    if (picked.length() == 0) fail(FaultKind::kCurve, "elements of an empty curve");
    picked = picked.slice(first, last);
  }
  if (dst_axis == 0) {
    regs_->set_c(static_cast<int>(reg), std::move(picked));
    return Flow::kNext;
  }
  auto column = picked.axis(sole_axis(picked));
  write_axis(reg, dst_axis, std::vector<int32_t>(column.begin(), column.end()), picked.piece_starts());
  return Flow::kNext;
}

Kernel::Flow Kernel::exec_MOV_CIR(const isa::Instruction& in) {
  unsigned reg = target(in.operands[0]);
  int axis = static_cast<int>(std::max(1u, in.operands[0].curve_ref().axis));
  size_t i = static_cast<size_t>(index_value(in.operands[1]));
  int32_t v = value(in.operands[2]);
  Curve& c = regs_->edit_c(static_cast<int>(reg));
  if (c.has_axis(axis) && i < c.length()) {
    c.axis_mut(axis)[i] = v;
    return Flow::kNext;
  }
  // Appending one element is allowed where it keeps every axis the same length: a curve of this axis only.
  bool only_this = (c.axes() & ~(periph::AxisMask{1} << axis)) == 0;
  size_t length = c.has_axis(axis) ? c.length() : 0;
  if (!only_this || i != length)
    fail(FaultKind::kCurve, "element " + std::to_string(i) + " is beyond the curve's " + std::to_string(c.length()) +
                                " elements (only the next element of a one-axis curve may be appended)");
  std::vector<int32_t> values;
  if (c.has_axis(axis)) values.assign(c.axis(axis).begin(), c.axis(axis).end());
  std::vector<uint32_t> starts = c.piece_starts();
  values.push_back(v);
  if (starts.empty()) starts.push_back(0);
  c.set_axis(axis, std::move(values), std::move(starts));
  return Flow::kNext;
}

Kernel::Flow Kernel::exec_MOV_CIN(const isa::Instruction& in) {
  unsigned reg = target(in.operands[0]);
  int axis = static_cast<int>(std::max(1u, in.operands[0].curve_ref().axis));
  int64_t b = index_value(in.operands[1]);
  Curve& c = regs_->edit_c(static_cast<int>(reg));
  auto values = c.axis_mut(axis);
  check_bits(values, b, b, "MOV");
  uint32_t& word = reinterpret_cast<uint32_t&>(values[static_cast<size_t>(b / 32)]);
  uint32_t mask = 1u << (b % 32);
  word = in.operands[2].word ? word | mask : word & ~mask;
  return Flow::kNext;
}

Kernel::Flow Kernel::exec_MOV_CIIR(const isa::Instruction& in) {
  unsigned reg = target(in.operands[0]);
  int axis = static_cast<int>(std::max(1u, in.operands[0].curve_ref().axis));
  int64_t first = index_value(in.operands[1]), last = index_value(in.operands[2]);
  uint32_t r = static_cast<uint32_t>(value(in.operands[3]));
  Curve& c = regs_->edit_c(static_cast<int>(reg));
  auto values = c.axis_mut(axis);
  check_bits(values, first, last, "MOV");
  for (int64_t b = first; b <= last; ++b) {
    uint32_t& word = reinterpret_cast<uint32_t&>(values[static_cast<size_t>(b / 32)]);
    uint32_t mask = 1u << (b % 32);
    word = ((r >> (b - first)) & 1u) ? word | mask : word & ~mask;
  }
  return Flow::kNext;
}

namespace {
// Elements start..end of the operand curve (both optional: the whole curve; only start: to the end).
Curve ranged(Curve c, const isa::Instruction& in, size_t first_index_operand, auto&& index) {
  if (in.count <= first_index_operand) return c;
  if (c.length() == 0) fault(FaultKind::kCurve, "elements of an empty curve");
  size_t first = static_cast<size_t>(index(in.operands[first_index_operand]));
  size_t last = in.count > first_index_operand + 1 ? static_cast<size_t>(index(in.operands[first_index_operand + 1]))
                                                   : c.length() - 1;
  return c.slice(first, last);
}
}  // namespace

Kernel::Flow Kernel::exec_REV_C(const isa::Instruction& in) {
  auto index = [this](const isa::Operand& op) { return index_value(op); };
  Curve c = ranged(operand_curve(in.operands[0]), in, 1, index);
  if (c.length() > 0) c = c.slice(c.length() - 1, 0);
  write_result(in.operands[0], std::move(c));
  return Flow::kNext;
}

Kernel::Flow Kernel::exec_OUT_C(const isa::Instruction& in) {
  dcu_only("OUT");
  auto index = [this](const isa::Operand& op) { return index_value(op); };
  if (in.count == 1 && in.operands[0].curve_ref().axis == 0)
    output(source(in.operands[0]), in.operands[0]);  // no copy in the common case
  else
    output(ranged(operand_curve(in.operands[0]), in, 1, index), in.operands[0]);
  return Flow::kNext;
}

Kernel::Flow Kernel::exec_OUT_CC(const isa::Instruction& in) {
  dcu_only("OUT");
  Curve joined = add_interpolated_axis(operand_curve(in.operands[0]), source(in.operands[1]));
  output(joined, in.operands[0]);
  regs_->set_c(0, std::move(joined));
  return Flow::kNext;
}

Kernel::Flow Kernel::exec_OUT_CIIC(const isa::Instruction& in) {
  dcu_only("OUT");
  auto index = [this](const isa::Operand& op) { return index_value(op); };
  Curve part = operand_curve(in.operands[0]);
  if (part.length() == 0) fail(FaultKind::kCurve, "elements of an empty curve");
  part = part.slice(static_cast<size_t>(index(in.operands[1])), static_cast<size_t>(index(in.operands[2])));
  Curve joined = add_interpolated_axis(part, source(in.operands[3]));
  output(joined, in.operands[0]);
  regs_->set_c(0, std::move(joined));
  return Flow::kNext;
}

Kernel::Flow Kernel::exec_DDY_CM(const isa::Instruction& in) {
  unsigned reg = target(in.operands[0]);
  int64_t base = in.operands[1].word;
  std::span<const uint32_t> words;
  if (in.count == 4) {
    int64_t start = index_value(in.operands[2]), end = index_value(in.operands[3]);
    if (start > end) fail(FaultKind::kMemory, "DDY byte range " + std::to_string(start) + ".." + std::to_string(end) + " runs backwards");
    words = ctx_.mmu.memory().words(base + start, base + end);
  } else if (in.count == 3) {
    fail(FaultKind::kMemory, "DDY needs both the start and the end of its byte range, or neither");
  } else {
    words = ctx_.mmu.memory().words_from(base);
  }
  dy10::Decoded decoded;
  try {
    decoded = dy10::decode(words);
  } catch (const dy10::Error& e) {
    fail(FaultKind::kEngine, std::string("the ΔY10 image does not decode: ") + e.what());
  }
  std::vector<uint32_t> as_words;
  as_words.reserve(decoded.samples.size());
  for (size_t i = 0; i < decoded.samples.size(); ++i) {
    int64_t v = decoded.samples[i];
    if (v < std::numeric_limits<int32_t>::min() || v > std::numeric_limits<int32_t>::max())
      fail(FaultKind::kEngine, "ΔY10 sample " + std::to_string(i) + " = " + std::to_string(v) + " does not fit 32 bits");
    as_words.push_back(static_cast<uint32_t>(v));
  }
  periph::SplitWords split = periph::split_pieces(as_words);
  write_axis(reg, in.operands[0].curve_ref().axis, std::move(split.values), std::move(split.piece_starts));
  return Flow::kNext;
}

// GCO's results: the curves in C(0); several of them set OF and leave their start indices in C(1).
Kernel::Flow Kernel::keep_offsets(Curve result) {
  bool several = result.piece_count() > 1;
  regs_->set_flag(Flag::OF, several);
  if (several) {
    Curve starts;
    starts.set_axis(1, std::vector<int32_t>(result.piece_starts().begin(), result.piece_starts().end()));
    regs_->set_c(1, std::move(starts));
  }
  regs_->set_c(0, std::move(result));
  return Flow::kNext;
}

Curve Kernel::offset_of(const Curve& base, int32_t radius) {
  return ctx_.offsets ? ctx_.offsets->offset(base, radius) : offset_curves(base, radius);
}

Kernel::Flow Kernel::exec_GCO_CV(const isa::Instruction& in) {
  return keep_offsets(offset_of(source(in.operands[0]), value(in.operands[1])));
}

Kernel::Flow Kernel::exec_GCO_CIIV(const isa::Instruction& in) {
  const Curve& base = source(in.operands[0]);
  if (base.length() == 0) fail(FaultKind::kCurve, "elements of an empty curve");
  Curve part = base.slice(static_cast<size_t>(index_value(in.operands[1])), static_cast<size_t>(index_value(in.operands[2])));
  return keep_offsets(offset_of(part, value(in.operands[3])));
}

namespace {
double fixed_to_double(int32_t v, uint32_t fpl) { return std::ldexp(static_cast<double>(v), -static_cast<int>(fpl)); }
}  // namespace

Kernel::Flow Kernel::exec_GPC_CVVV(const isa::Instruction& in) {
  unsigned reg = target(in.operands[0]);
  regs_->set_c(static_cast<int>(reg), circle_points(value(in.operands[1]), value(in.operands[2]),
                                                     fixed_to_double(value(in.operands[3]), ctx_.fpl)));
  return Flow::kNext;
}

Kernel::Flow Kernel::exec_GPB_CCVV(const isa::Instruction& in) {
  unsigned reg = target(in.operands[0]);
  regs_->set_c(static_cast<int>(reg), resample_curve(source(in.operands[1]), value(in.operands[2]), value(in.operands[3])));
  return Flow::kNext;
}

Kernel::Flow Kernel::exec_HTM_CC(const isa::Instruction& in) {
  auto raw = source_axis(in.operands[1]);
  std::vector<double> params;
  for (size_t i = 0; i < raw.size(); ++i) {
    bool angle = (raw.size() == 3 && i == 2) || (raw.size() == 6 && i >= 3);
    params.push_back(angle ? fixed_to_double(raw[i], ctx_.fpl) : raw[i]);
  }
  regs_->set_c(0, transform_curve(source(in.operands[0]), params));
  return Flow::kNext;
}

Kernel::Flow Kernel::exec_PLC_V(const isa::Instruction& in) {
  dcu_only("PLC");
  ctx_.dcu.plc().load(static_cast<uint32_t>(value(in.operands[0])));
  return Flow::kNext;
}

Kernel::Flow Kernel::exec_EVE_V(const isa::Instruction& in) {
  dcu_only("EVE");
  ctx_.dcu.event(value(in.operands[0]));
  return Flow::kNext;
}

Kernel::Flow Kernel::exec_CON_CC(const isa::Instruction& in) {
  Curve head = operand_curve(in.operands[0]), tail = operand_curve(in.operands[1]);
  unsigned head_axis = in.operands[0].curve_ref().axis, tail_axis = in.operands[1].curve_ref().axis;
  if (head_axis && tail_axis && head_axis != tail_axis) {
    // Two named axes: the second's values continue the first's axis.
    auto values = tail.axis(static_cast<int>(tail_axis));
    Curve renamed;
    renamed.set_axis(static_cast<int>(head_axis), std::vector<int32_t>(values.begin(), values.end()), tail.piece_starts());
    tail = std::move(renamed);
  }
  regs_->set_c(0, head.concatenated(tail));
  return Flow::kNext;
}

namespace {
// Applies f to the named axis (or every axis) of the curve, setting OF/UF like scalar arithmetic.
template <class F>
Curve map_values(Curve c, unsigned axis, periph::RegisterFile& regs, F f) {
  bool over = false, under = false;
  for (int k = 1; k <= periph::kMaxAxis; ++k) {
    if (!c.has_axis(k) || (axis && static_cast<unsigned>(k) != axis)) continue;
    for (int32_t& v : c.axis_mut(k)) {
      int64_t r = f(int64_t{v});
      over |= r > std::numeric_limits<int32_t>::max();
      under |= r < std::numeric_limits<int32_t>::min();
      v = static_cast<int32_t>(static_cast<uint32_t>(r));
    }
  }
  regs.set_flag(Flag::OF, over);
  regs.set_flag(Flag::UF, under);
  return c;
}
}  // namespace

Kernel::Flow Kernel::exec_ADD_CV(const isa::Instruction& in) {
  int64_t bias = value(in.operands[1]);
  unsigned axis = in.operands[0].curve_ref().axis;
  write_result(in.operands[0], map_values(operand_curve(in.operands[0]), axis, *regs_, [&](int64_t v) { return v + bias; }));
  return Flow::kNext;
}

Kernel::Flow Kernel::exec_MUL_CV(const isa::Instruction& in) {
  int64_t scale = value(in.operands[1]);
  unsigned axis = in.operands[0].curve_ref().axis;
  write_result(in.operands[0], map_values(operand_curve(in.operands[0]), axis, *regs_,
                                          [&](int64_t v) { return fixed_multiply(v, scale, ctx_.fpl); }));
  return Flow::kNext;
}

// ---------------------------------------------------------------- queries

Kernel::Flow Kernel::exec_QLC_C(const isa::Instruction& in) {
  regs_->set_r(0, static_cast<int32_t>(source(in.operands[0]).length()));
  return Flow::kNext;
}

Kernel::Flow Kernel::exec_QDC_C(const isa::Instruction& in) {
  regs_->set_r(0, source(in.operands[0]).dimension());
  return Flow::kNext;
}

Kernel::Flow Kernel::exec_QAC_C(const isa::Instruction& in) {
  const Curve& c = source(in.operands[0]);
  int dim = static_cast<int>(ctx_.dim);
  if (c.axes() >> (dim + 1)) fail(FaultKind::kCurve, "the curve has an axis beyond DIM " + std::to_string(dim));
  int32_t bits = 0;
  for (int k = 1; k <= dim; ++k)
    if (c.has_axis(k)) bits |= 1 << (dim - k);  // axis 1 is the most significant bit: XYZ = 4 2 1
  regs_->set_r(0, bits);
  return Flow::kNext;
}

}  // namespace vepro::vm
