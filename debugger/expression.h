// Expressions of `print`, `break ... if` and `watch`: numbers, symbols, registers, flags, memory, curve elements.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "debugger/symbols.h"
#include "vm/machine.h"

namespace vepro::debugger {

// Where an expression is evaluated: the registers of `kernel` (a `Kk.` prefix switches to kernel k).
struct EvalContext {
  vm::Machine& machine;
  const Symbols& symbols;
  int kernel = 0;
};

// A curve register named in a command: [Kk.]C(i) or [Kk.]C(i.n).
struct CurveName {
  std::optional<int> kernel;  // none: the context's kernel
  int index = 0;
  int axis = 0;  // 0: the whole register
};
// Nothing when the text is not a curve register name; throws std::invalid_argument for a malformed one.
std::optional<CurveName> parse_curve_name(const std::string& text);

// Grammar (C precedence): || && == != < <= > >= + - * / % unary - ! ( ), and the operands
//   123 0x7b b1111011   numbers
//   NAME                a DEF (its register), an EQU (the memory word at it, as in VEPRO operands), a label (its address)
//   R(n) S P PC         registers, the status word, the PLC word, the code address of the kernel's next instruction
//   EF LT ZF GT OF UF LI OE   one status flag (0 or 1)
//   @ADDR               the memory word at a byte address (an operand)
//   C(i.n)[k] C(i)[k]   element k of a curve axis (the whole form for a one-axis register)
//   len(C(i))           the number of points of a curve register
//   Kk.OPERAND          the operand read in kernel k's registers
// Values are 64-bit; division by zero and unknown names are errors.
class Expression {
 public:
  // Throws std::invalid_argument with the column and the reason.
  static Expression parse(const std::string& text, const Symbols& symbols);
  // Throws std::invalid_argument (or periph::FaultError for memory without data) when it cannot be evaluated.
  int64_t evaluate(const EvalContext& context) const { return eval_(context); }
  const std::string& text() const { return text_; }

 private:
  using Eval = std::function<int64_t(const EvalContext&)>;
  Expression(std::string text, Eval eval) : text_(std::move(text)), eval_(std::move(eval)) {}
  friend class Parser;
  std::string text_;
  Eval eval_;
};

}  // namespace vepro::debugger
