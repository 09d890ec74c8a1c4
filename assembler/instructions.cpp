// Pass 2, instructions: resolves operands, picks the table row, expands compound operands, emits the words.
#include "assembler/passes.h"

namespace vepro::assembler::pass {

std::optional<Resolved> Assembler::resolve(const OperandSyntax& op, uint32_t index) {
  Resolved r;
  switch (op.kind) {
    case OperandKind::reg: {
      auto v = evaluate(op.expr, index, Context::value);
      if (!v) return std::nullopt;
      if (*v < 0 || *v >= isa::kRegisterCount) return fail_operand(index, op.column, "register index " + std::to_string(*v) + " is outside 0..1023");
      r.operand = Operand::reg(static_cast<unsigned>(*v));
      return r;
    }
    case OperandKind::curve: {
      auto v = evaluate(op.expr, index, Context::value);
      if (!v) return std::nullopt;
      const uint32_t ncr = program_.config.ncr;
      if (*v < 0 || *v >= ncr)
        return fail_operand(index, op.column, "curve register C(" + std::to_string(*v) + ") is outside C(0)..C(" + std::to_string(ncr - 1) + ")" +
                                                   (ncr < isa::kCurveCount ? " declared by NCR " + std::to_string(ncr) : ""));
      int64_t axis = 0;
      if (!op.axis.empty()) {
        auto a = evaluate(op.axis, index, Context::value);
        if (!a) return std::nullopt;
        axis = *a;
        if (axis < 1 || axis > program_.config.dim)
          return fail_operand(index, op.axis.column, "axis " + std::to_string(axis) + " is outside 1.." + std::to_string(program_.config.dim) + " (DIM " + std::to_string(program_.config.dim) + ")");
      }
      r.operand = Operand::curve({static_cast<unsigned>(*v), static_cast<unsigned>(axis), op.kernel});
      return r;
    }
    case OperandKind::flag: r.operand = Operand::flag(static_cast<isa::Flag>(op.flag)); return r;
    case OperandKind::memory: {
      auto v = evaluate(op.expr, index, Context::value);
      if (!v) return std::nullopt;
      return memory_operand(*v, index, op.column, {});
    }
    case OperandKind::value:
    case OperandKind::constant: {
      auto v = evaluate(op.expr, index, op.kind == OperandKind::value ? Context::value : Context::immediate);
      if (!v) return std::nullopt;
      r.operand = Operand::immediate(static_cast<int32_t>(word_of(*v, index, op.column)));
      r.plain_constant = op.kind == OperandKind::constant && *v >= 0 && *v <= UINT32_MAX;
      return r;
    }
    case OperandKind::name: return resolve_name(op.name, index, op.column, true);
    case OperandKind::compound:
      if (auto it = symbol_index_.find(op.name); !op.name.empty() && it != symbol_index_.end() && symbols_[it->second].kind == object::SymbolKind::label) {
        symbols_[it->second].used = true;
        return fail_operand(index, op.column, "'" + std::string(op.name) + "' is a code label: a label cannot take + - * (there is no label arithmetic)");
      }
      r.operand = Operand::reg(isa::kScratchRegister);
      return r;
    case OperandKind::string: return fail_operand(index, op.column, "a string is only allowed in directives");
  }
  return std::nullopt;
}

std::optional<Resolved> Assembler::fail_operand(uint32_t index, uint32_t column, std::string message) {
  error(index, column, std::move(message));
  return std::nullopt;
}

std::optional<Resolved> Assembler::memory_operand(int64_t address, uint32_t index, uint32_t column, std::string_view name) {
  auto what = [&] { return name.empty() ? "memory address " + std::to_string(address) : "'" + std::string(name) + "' (EQU " + hex(static_cast<uint32_t>(address)) + ")"; };
  if (address < 0 || address > UINT32_MAX) return fail_operand(index, column, what() + " is outside the 32-bit address space");
  if (address % 4) return fail_operand(index, column, what() + " is not word-aligned: a memory word operand needs a multiple of 4");
  Resolved r;
  r.operand = Operand::memory(static_cast<uint32_t>(address));
  return r;
}

std::optional<Resolved> Assembler::resolve_name(std::string_view name, uint32_t index, uint32_t column, bool labels_allowed) {
  auto it = symbol_index_.find(name);
  if (it == symbol_index_.end()) return fail_operand(index, column, "undefined name '" + std::string(name) + "'");
  Symbol& s = symbols_[it->second];
  s.used = true;
  Resolved r;
  if (s.kind == object::SymbolKind::label) {
    if (!labels_allowed) return fail_operand(index, column, "'" + std::string(name) + "' is a code label, not a register or memory word");
    r.operand = Operand::code(0);
    r.label = it->second;
    return r;
  }
  auto v = symbol_value(it->second);
  if (!v) return std::nullopt;
  if (s.kind == object::SymbolKind::def) {
    r.operand = Operand::reg(*v);
    return r;
  }
  return memory_operand(*v, index, column, name);
}

bool Assembler::accepts(char letter, const Resolved& r) {
  if ((letter == 'L' || letter == 'l') && r.plain_constant) return true;
  return isa::allowed_modes(letter) & (1u << static_cast<unsigned>(r.operand.mode));
}

void Assembler::assemble_instruction(uint32_t index) {
  const Statement& st = statements_[index];
  auto ops = syntax_.operands_of(st);
  if (ops.size() > isa::kMaxOperands) return error(index, ops[isa::kMaxOperands].column, "more than 6 operands");
  std::array<Resolved, isa::kMaxOperands> resolved;
  const OperandSyntax* compound = nullptr;
  bool ok = true;
  for (size_t k = 0; k < ops.size(); ++k) {
    if (ops[k].kind == OperandKind::compound) {
      if (compound) {
        error(index, ops[k].column, "only one compound operand per instruction: both would be computed in R(0)");
        ok = false;
      }
      compound = &ops[k];
    }
    auto r = resolve(ops[k], index);
    if (!r) ok = false;
    else resolved[k] = *r;
  }
  if (!ok) return;

  const isa::Row* chosen = nullptr;
  Op op{};
  for (Op candidate : st.rows()) {
    const isa::Row& row = isa::row(candidate);
    if (ops.size() < row.min_operands() || ops.size() > row.max_operands()) continue;
    bool fits = true;
    for (size_t k = 0; k < ops.size() && fits; ++k) fits = accepts(row.shape[k], resolved[k]);
    if (fits) {
      chosen = &row;
      op = candidate;
      break;
    }
  }
  if (!chosen) return no_matching_row(index, resolved, ops.size());

  isa::Instruction in{op, static_cast<unsigned>(ops.size()), {}};
  uint32_t label_slot = kNone;
  for (size_t k = 0; k < ops.size(); ++k) {
    in.operands[k] = resolved[k].operand;
    if ((chosen->shape[k] == 'L' || chosen->shape[k] == 'l') && resolved[k].plain_constant) in.operands[k] = Operand::code(resolved[k].operand.word);
    if (resolved[k].label != kNone) label_slot = static_cast<uint32_t>(k);
  }
  if (auto why = isa::validate(in)) return error(index, st.mnemonic_column, *why);
  if (!check_statically(in, *chosen, ops, resolved, index)) return;

  if (compound) {
    for (size_t k = 0; k < ops.size(); ++k)
      if (&ops[k] != compound && in.operands[k].mode == Mode::reg && in.operands[k].word == isa::kScratchRegister)
        return error(index, ops[k].column, "R(0) cannot be an operand next to a compound operand, which is computed in R(0)");
    if (!expand(*compound, index)) return;
  } else {
    track_r0(in, index);
  }
  emit(in, index, label_slot == kNone ? kNone : resolved[label_slot].label);
  if (in.op == Op::END_N) end_block(in.operands[0].word, index);
}

bool Assembler::check_statically(const isa::Instruction& in, const isa::Row& row, std::span<const OperandSyntax> ops,
                      const std::array<Resolved, isa::kMaxOperands>& resolved, uint32_t index) {
  if (writes_first_curve(in.op) && in.operands[0].curve_ref().kernel >= 0) {
    const std::string k = std::to_string(in.operands[0].curve_ref().kernel);
    error(index, ops[0].column, "K" + k + ".C registers cannot be written: " + std::string(row.mnemonic) +
                                    " writes its first operand, and a kernel writes only its own registers (K" + k + ".C reads what kernel " + k + " published)");
    return false;
  }
  if (in.op == Op::TIC_N && in.count == 1 && in.operands[0].value() != static_cast<int32_t>(open_block_)) {
    const std::string k = std::to_string(in.operands[0].value());
    error(index, ops[0].column, "TIC " + k + " outside block " + k + " (" + (open_block_ ? "in block " + std::to_string(open_block_) : std::string("in the master's code")) +
                                    "): only kernel " + k + " may execute it; TIC without an operand signals for whichever kernel runs it");
    return false;
  }
  if (in.op == Op::STA_N) sta_masks_.push_back({index, ops[0].column, in.operands[0].word});
  for (size_t k = 0; k < in.count; ++k) {
    const char slot = row.shape[k];
    if ((slot == 'L' || slot == 'l') && in.operands[k].mode == Mode::code && resolved[k].label == kNone)
      code_constants_.push_back({index, ops[k].column, in.operands[k].word});
    if (slot == 'M' && k + 2 < in.count && in.operands[k + 1].mode == Mode::immediate && in.operands[k + 2].mode == Mode::immediate) {
      const int64_t a = in.operands[k + 1].value(), b = in.operands[k + 2].value();
      if (a < 0 || b < 0) continue;  // a negative index is the VM's to report
      const int64_t lo = std::min(a, b), hi = std::max(a, b), base = in.operands[k].word;
      if ((base + lo) % 4 || (base + hi + 1) % 4) {
        error(index, ops[k + 1].column, "bytes " + std::to_string(a) + "," + std::to_string(b) + " do not cover whole words: memory ranges count bytes, inclusive, " +
                                            "from a multiple of 4 to one less than a multiple of 4 (the words 0..2 are 0,11, reversed 11,0)");
        return false;
      }
    }
  }
  return true;
}

void Assembler::check_layout() {
  for (const Pending& p : sta_masks_)
    for (uint32_t k = 1; k <= isa::kMaxKernel; ++k)
      if ((p.value >> (k - 1) & 1u) &&
          std::none_of(program_.blocks.begin(), program_.blocks.end(), [k](const object::Block& b) { return b.kernel == k; }))
        error(p.statement, p.column, "STA starts kernel " + std::to_string(k) + ", which has no BGN " + std::to_string(k) + " block");
  const uint64_t origin = program_.code_origin, end = program_.code_end();
  for (const Pending& p : code_constants_) {
    if (p.value <= origin || p.value >= end) continue;  // outside the code or at its ends: the VM reports a jump there
    uint64_t word = (p.value - origin) / 4;
    if (p.value % 4 == 0 && instruction_start_[word]) continue;
    while (word > 0 && !instruction_start_[word]) --word;
    error(p.statement, p.column, "the jump target " + hex(p.value) + " is inside the instruction at " + hex(origin + 4 * word) + ", not at its start");
  }
}

void Assembler::no_matching_row(uint32_t index, const std::array<Resolved, isa::kMaxOperands>& resolved, size_t count) {
  const Statement& st = statements_[index];
  std::string given;
  for (size_t k = 0; k < count; ++k) given += (k ? ", " : "") + std::string(slot_kind_name(resolved[k]));
  std::string forms;
  for (Op candidate : st.rows()) {
    const isa::Row& row = isa::row(candidate);
    forms += (forms.empty() ? "" : ", ") + std::string(row.mnemonic) + (row.shape.empty() ? "" : " ") + std::string(row.shape);
  }
  error(index, st.mnemonic_column, "no form of " + std::string(isa::row(st.rows().front()).mnemonic) + " takes (" + given + "); the forms are " + forms +
                                       " (R register, V value, I integer, N immediate, M memory, C curve, F flag, L label; lowercase = optional)");
}

bool Assembler::expand(const OperandSyntax& op, uint32_t index) {
  std::optional<Resolved> base;
  if (op.name.empty()) {
    OperandSyntax reg = op;
    reg.kind = OperandKind::reg;
    base = resolve(reg, index);
  } else {
    base = resolve_name(op.name, index, op.column, false);
  }
  if (!base) return false;
  if (base->operand.mode == Mode::reg && base->operand.word == isa::kScratchRegister) note_r0_read(index);
  if (r0_set_at_ != kNone && r0_clobbered_at_ == kNone) {
    r0_clobbered_at_ = index;
    r0_clobbered_column_ = op.column;
  }
  std::vector<isa::Instruction> steps;
  steps.push_back({Op::MOV_RV, 2, {Operand::reg(isa::kScratchRegister), base->operand}});
  for (uint32_t k = op.first_step; k < op.first_step + op.step_count; ++k) {
    const detail::Step& step = syntax_.steps[k];
    auto v = evaluate(step.value, index, Context::immediate);
    if (!v) return false;
    int64_t constant = step.op == '-' ? -*v : *v;
    Op row = Op::ADD_RV;
    if (step.op == '*') {
      // MUL is fixed point with FPL fraction bits, so the constant is scaled up to multiply by exactly v.
      row = Op::MUL_RV;
      if (__builtin_mul_overflow(constant, int64_t{1} << program_.config.fpl, &constant)) {
        overflow(index, step.value.column);
        return false;
      }
    }
    if (constant < INT32_MIN || constant > INT32_MAX) {
      error(index, step.value.column, "constant " + std::to_string(constant) + " of the compound operand does not fit in a signed 32-bit immediate");
      return false;
    }
    steps.push_back({row, 2, {Operand::reg(isa::kScratchRegister), Operand::immediate(static_cast<int32_t>(constant))}});
  }
  for (const isa::Instruction& in : steps) emit(in, index, kNone);
  return true;
}

void Assembler::note_r0_read(uint32_t index) {
  if (r0_clobbered_at_ != kNone) {
    warning(r0_clobbered_at_, r0_clobbered_column_, "this compound operand is computed in R(0), overwriting the R(0) set at " + where(r0_set_at_) + " and read at " + where(index) +
                                     " (R(0) is the assembler's scratch register)");
    r0_set_at_ = kNone;
  }
  r0_clobbered_at_ = kNone;
}

void Assembler::track_r0(const isa::Instruction& in, uint32_t index) {
  bool reads = false, writes = writes_r0_implicitly(in.op);
  for (size_t k = 0; k < in.count; ++k) {
    if (in.operands[k].mode != Mode::reg || in.operands[k].word != isa::kScratchRegister) continue;
    const Access access = k == 0 ? first_operand_access(in.op) : Access::read;
    reads |= access != Access::write;
    writes |= access != Access::read;
  }
  if (reads) note_r0_read(index);
  if (writes) {
    r0_set_at_ = index;
    r0_clobbered_at_ = kNone;
  }
}

void Assembler::emit(const isa::Instruction& in, uint32_t index, uint32_t label) {
  const Statement& st = statements_[index];
  if (flow_ended_at_ != kNone && pending_labels_.empty() && pending_blocks_.empty()) {
    warning(index, st.mnemonic_column, "unreachable: no label since the " + std::string(isa::row(flow_ended_by_).mnemonic) + " at " + where(flow_ended_at_));
    flow_ended_at_ = kNone;
    unreachable_ = true;
  }
  if (!pending_labels_.empty() || !pending_blocks_.empty()) flow_ended_at_ = kNone, unreachable_ = false;
  const uint32_t here = address();
  if (program_.code_end() + 4 * in.size() > (1ull << 32)) return error(index, st.mnemonic_column, "the code runs past the 32-bit address space");
  for (uint32_t s : pending_labels_) symbols_[s].value = here;
  pending_labels_.clear();
  for (const auto& [kernel, statement] : pending_blocks_) program_.blocks.push_back({kernel, here});
  pending_blocks_.clear();
  const size_t at = program_.code.size();
  isa::encode(in, program_.code);
  instruction_start_.resize(program_.code.size(), 0);
  instruction_start_[at] = 1;
  if (label != kNone) {
    for (size_t k = 0; k < in.count; ++k)
      if (in.operands[k].mode == Mode::code) fixups_.push_back({at + 1 + k, label});
  }
  record_line(here, st);
  if (ends_flow(in.op)) {
    flow_ended_at_ = index;
    flow_ended_by_ = in.op;
  }
  last_instruction_ = index;
  last_ends_flow_ = ends_flow(in.op) || unreachable_;  // unreachable code cannot run past the end either
}

void Assembler::record_line(uint32_t here, const Statement& st) {
  if (loc_mode_ && !loc_.present) return;
  const std::string& name = loc_mode_ ? loc_.file : files_[st.file].name;
  if (&name != last_file_name_ || name != last_file_copy_) {  // consecutive lines are nearly always from one file
    auto [it, inserted] = file_ids_.try_emplace(name, static_cast<uint32_t>(program_.files.size()));
    if (inserted) program_.files.push_back(name);
    last_file_name_ = &name;
    last_file_copy_ = name;
    last_file_id_ = it->second;
  }
  program_.lines.push_back({here, last_file_id_, loc_mode_ ? loc_.line : st.line, loc_mode_ ? loc_.column : st.mnemonic_column});
}

void Assembler::end_block(uint32_t kernel, uint32_t index) {
  if (open_block_ == kernel) {
    open_block_ = 0;
    return;
  }
  warning(index, statements_[index].mnemonic_column,
          "END " + std::to_string(kernel) + " without BGN " + std::to_string(kernel) + (open_block_ ? " (block " + std::to_string(open_block_) + " is open)" : ""));
}

}  // namespace vepro::assembler::pass
