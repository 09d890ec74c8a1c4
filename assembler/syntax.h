// Parsed form of source lines, shared by the parser and the assembler passes (internal to vepro_asm).
#pragma once

#include "isa/isa.h"

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace vepro::assembler::detail {

// Expressions are stored in reverse Polish order in Syntax::nodes, so evaluation needs no tree.
enum class ExprOp : uint8_t { number, name, value_of, negate, add, subtract, multiply, divide };
struct ExprNode {
  ExprOp op;
  uint32_t column;
  int64_t number = 0;     // ExprOp::number
  std::string_view name;  // ExprOp::name (bare) and ExprOp::value_of (#name)
};
struct Expr {
  uint32_t first = 0, size = 0;  // nodes[first, first + size)
  uint32_t column = 0;
  bool empty() const { return size == 0; }
};

enum class OperandKind : uint8_t {
  reg,       // R(expr)
  curve,     // [Kk.]C(expr[.expr])
  flag,      // EF LT ZF GT OF UF LI OE
  memory,    // @expr
  value,     // #expr: an immediate in which EQU names stand for their values
  constant,  // any other expression: an immediate, or a code address in an L slot
  name,      // a bare symbol: DEF register, EQU memory word or code label
  compound,  // a name or R(expr) followed by + - * steps: computed in R(0) before the instruction
  string,    // "text", directives only
};

struct Step {
  char op;  // '+', '-' or '*'
  Expr value;
};

struct OperandSyntax {
  OperandKind kind = OperandKind::constant;
  uint32_t column = 0;
  Expr expr;                 // register index, curve index, address or value
  Expr axis;                 // curve axis; empty = the whole register
  int kernel = -1;           // curve: Kk. qualifier
  uint8_t flag = 0;          // OperandKind::flag
  std::string_view name;     // name, compound base name (empty when the base is R(expr)), string text
  uint32_t first_step = 0, step_count = 0;
};

// In the order of isa::kDirectives.
enum class Directive : uint8_t { EQU, DEF, BGN, DIM, DIO, FPL, NCR, SIL, WOR, SFZ, SCZ, SLK, SRA, SMT, SHX, ORG, ENTRY, DATA, DATAFILE, DY10FILE, INCLUDE, LOC };

enum class StatementKind : uint8_t { empty, instruction, directive };

// The words a line can start with.
struct Keyword {
  std::span<const isa::Op> rows;  // an instruction mnemonic (or alias) when non-empty
  bool is_directive = false;
  Directive directive{};
};
// Looks a word up case-insensitively; nullptr when it is neither a mnemonic nor a directive.
const Keyword* find_keyword(std::string_view word);
// The mnemonic, alias or directive (upper case) one edit from `word` (two for words of 5 or more letters), for
// "did you mean SOE?"; empty when there is none.
std::string nearest_keyword(std::string_view word);
// Mnemonics, directives, flag names, binary literals (b0101) and kernel prefixes (K1) cannot be symbol names.
bool is_reserved(std::string_view name);
// Flag index for a flag name (any case), or -1.
int find_flag(std::string_view word);

// One source line. Kept compact (a million-line program holds a million of these): the label and
// mnemonic are stored as columns and lengths within the line's text.
struct Statement {
  const char* line_begin = nullptr;
  uint32_t line_length = 0;
  uint32_t file = 0;  // index into the assembler's file list
  uint32_t line = 0;
  uint32_t label_column = 0;  // 0 when there is no label
  uint32_t mnemonic_column = 0;
  uint32_t first_operand = 0, operand_count = 0;
  const Keyword* keyword = nullptr;
  uint16_t label_length = 0;
  uint8_t mnemonic_length = 0;
  bool bare_label = false;  // a word alone on its line without a colon: a label, or a misspelt mnemonic
  StatementKind kind = StatementKind::empty;
  Directive directive{};

  std::string_view text() const { return {line_begin, line_length}; }
  std::string_view label() const { return label_column ? text().substr(label_column - 1, label_length) : std::string_view(); }
  std::string_view mnemonic() const { return mnemonic_column ? text().substr(mnemonic_column - 1, mnemonic_length) : std::string_view(); }
  std::span<const isa::Op> rows() const { return keyword ? keyword->rows : std::span<const isa::Op>(); }
};

// Arenas that statements index into.
struct Syntax {
  std::vector<ExprNode> nodes;
  std::vector<OperandSyntax> operands;
  std::vector<Step> steps;
  std::span<const OperandSyntax> operands_of(const Statement& s) const {
    return std::span(operands).subspan(s.first_operand, s.operand_count);
  }
};

// Parses one line into `statement` (and the arenas). On a syntax error returns false with the column
// and message; the statement is then left empty.
struct ParseError {
  uint32_t column;
  std::string message;
};
bool parse_line(std::string_view text, Statement& statement, Syntax& syntax, ParseError& error);

}  // namespace vepro::assembler::detail
