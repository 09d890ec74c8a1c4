// Constant expressions and the EQU/DEF symbols they name, evaluated on first use.
#include "assembler/passes.h"

namespace vepro::assembler::pass {

std::optional<int64_t> Assembler::evaluate(const Expr& e, uint32_t statement, Context context) {
  std::array<int64_t, kMaxEvalStack> stack;
  size_t top = 0;
  for (uint32_t k = e.first; k < e.first + e.size; ++k) {
    const detail::ExprNode& n = syntax_.nodes[k];
    int64_t v = 0;
    switch (n.op) {
      case ExprOp::number: v = n.number; break;
      case ExprOp::name:
      case ExprOp::value_of: {
        if (n.op == ExprOp::name && context == Context::immediate) {
          error(statement, n.column, "'" + std::string(n.name) + "' inside an immediate expression: write #" + std::string(n.name) +
                                         " for the value it names (a memory word operand must come first, as in " + std::string(n.name) + "*2)");
          return std::nullopt;
        }
        auto value = constant_symbol(n.name, statement, n.column);
        if (!value) return std::nullopt;
        v = *value;
        break;
      }
      case ExprOp::negate:
        if (stack[top - 1] == INT64_MIN) return overflow(statement, n.column);
        stack[top - 1] = -stack[top - 1];
        continue;
      default: {
        const int64_t b = stack[--top], a = stack[top - 1];
        int64_t r = 0;
        bool bad = false;
        switch (n.op) {
          case ExprOp::add: bad = __builtin_add_overflow(a, b, &r); break;
          case ExprOp::subtract: bad = __builtin_sub_overflow(a, b, &r); break;
          case ExprOp::multiply: bad = __builtin_mul_overflow(a, b, &r); break;
          case ExprOp::divide:
            if (b == 0) {
              error(statement, n.column, "division by zero");
              return std::nullopt;
            }
            bad = a == INT64_MIN && b == -1;
            r = bad ? 0 : a / b;
            break;
          default: break;
        }
        if (bad) return overflow(statement, n.column);
        stack[top - 1] = r;
        continue;
      }
    }
    if (top == stack.size()) {
      error(statement, n.column, "expression too complex");
      return std::nullopt;
    }
    stack[top++] = v;
  }
  return stack[0];
}

std::optional<int64_t> Assembler::overflow(uint32_t statement, uint32_t column) {
  error(statement, column, "arithmetic overflow in a constant expression (beyond 64 bits)");
  return std::nullopt;
}

std::optional<int64_t> Assembler::constant_symbol(std::string_view name, uint32_t statement, uint32_t column) {
  auto it = symbol_index_.find(name);
  if (it == symbol_index_.end()) {
    error(statement, column, "undefined name '" + std::string(name) + "'");
    return std::nullopt;
  }
  Symbol& s = symbols_[it->second];
  s.used = true;
  if (s.kind == object::SymbolKind::def) {
    error(statement, column, "'" + std::string(name) + "' names a register (DEF), not a number");
    return std::nullopt;
  }
  if (s.kind == object::SymbolKind::label) {
    error(statement, column, "'" + std::string(name) + "' is a code label; labels are only branch targets and ENTRY");
    return std::nullopt;
  }
  if (!symbol_value(it->second)) return std::nullopt;
  return s.number;
}

std::optional<uint32_t> Assembler::symbol_value(uint32_t index) {
  Symbol& s = symbols_[index];
  if (s.state == Symbol::State::done) return s.value;
  if (s.state == Symbol::State::failed) return std::nullopt;
  const Statement& st = statements_[s.statement];
  if (s.state == Symbol::State::evaluating) {
    error(s.statement, st.label_column, "'" + std::string(s.name) + "' is defined in terms of itself");
    s.state = Symbol::State::failed;
    return std::nullopt;
  }
  s.state = Symbol::State::evaluating;
  auto ops = syntax_.operands_of(st);
  std::optional<uint32_t> value;
  if (s.kind == object::SymbolKind::def) {
    if (ops.size() != 1 || ops[0].kind != OperandKind::reg) {
      error(s.statement, st.mnemonic_column, "DEF takes one register, as in X DEF R(1)");
    } else if (auto r = evaluate(ops[0].expr, s.statement, Context::value)) {
      if (*r < 0 || *r >= isa::kRegisterCount) error(s.statement, ops[0].column, "register index " + std::to_string(*r) + " is outside 0..1023");
      else value = static_cast<uint32_t>(*r);
    }
  } else {
    if (ops.size() != 1 || ops[0].kind == OperandKind::string) {
      error(s.statement, st.mnemonic_column, "EQU takes one expression, as in Rtab EQU 0x10");
    } else if (auto v = evaluate(ops[0].expr, s.statement, Context::value)) {
      if (*v < INT32_MIN || *v > UINT32_MAX) error(s.statement, ops[0].column, "EQU value " + std::to_string(*v) + " does not fit in 32 bits");
      else value = static_cast<uint32_t>(*v);
      s.number = *v;
    }
  }
  if (!value) {
    s.state = Symbol::State::failed;
    return std::nullopt;
  }
  s.state = Symbol::State::done;
  s.value = *value;
  return value;
}

uint32_t Assembler::word_of(int64_t v, uint32_t statement, uint32_t column) {
  if (v < INT32_MIN || v > UINT32_MAX)
    warning(statement, column, "value " + std::to_string(v) + " does not fit in 32 bits; it is stored as " + std::to_string(static_cast<int32_t>(static_cast<uint32_t>(v))));
  return static_cast<uint32_t>(v);
}

}  // namespace vepro::assembler::pass
