// The assembler's shared state and the declarations of its passes; each pass is defined in its own file
// (load.cpp, expressions.cpp, layout.cpp, instructions.cpp, finish.cpp), the driver in assembler.cpp.
#pragma once

#include "assembler/assembler.h"
#include "assembler/syntax.h"
#include "dy10/container.h"
#include "isa/isa.h"
#include <algorithm>
#include <array>
#include <cstdio>
#include <deque>
#include <map>
#include <unordered_map>

namespace vepro::assembler::pass {


using detail::Directive;
using detail::Expr;
using detail::ExprOp;
using detail::OperandKind;
using detail::OperandSyntax;
using detail::Statement;
using detail::StatementKind;
using isa::Mode;
using isa::Op;
using isa::Operand;

constexpr uint32_t kNone = UINT32_MAX;
constexpr int kMaxIncludeDepth = 16;
constexpr size_t kMaxNameLength = 255;  // what a .vbin symbol can hold
constexpr size_t kMaxEvalStack = 256;

inline std::string hex(uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "0x%llX", static_cast<unsigned long long>(v));
  return buf;
}

inline std::string directory_of(const std::string& path) {
  size_t slash = path.rfind('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

struct SourceFile {
  std::string name;
  std::string owned;      // an included file's text; the main source is the caller's
  std::string_view text;
};

struct Symbol {
  std::string_view name;
  object::SymbolKind kind;
  uint32_t statement;  // where it is defined
  enum class State : uint8_t { pending, evaluating, done, failed } state = State::pending;
  bool used = false;
  bool block_label = false;
  uint32_t value = 0;   // as stored in the .vbin: label address, EQU value's low 32 bits, register index
  int64_t number = 0;   // EQU: the value as written, for expressions (-1 stays -1)
};

struct DataItem {
  uint32_t address;
  std::vector<uint32_t> words;
  uint32_t statement;
};

constexpr size_t kEntryFixup = SIZE_MAX;

struct Fixup {
  size_t word;  // index into code, or kEntryFixup for the entry address
  uint32_t symbol;
};

// A resolved operand; `label` is set when it is a code label whose address is fixed up later.
struct Resolved {
  Operand operand;
  uint32_t label = kNone;
  bool plain_constant = false;  // a constant expression: may stand for a code address in an L slot
};

enum class Context { value, immediate };  // value: bare EQU names are their values; immediate: they are refused

// Which way an instruction uses its first operand when it is a register.
enum class Access { read, write, read_write };
inline Access first_operand_access(Op op) {
  switch (op) {
    case Op::MOV_RV: case Op::MOV_RCI: case Op::MOV_RCII: case Op::CLC_R: return Access::write;
    case Op::ADD_RV: case Op::MUL_RV: case Op::NEG_R: case Op::ABS_R: case Op::DEC_R: case Op::INC_R: return Access::read_write;
    default: return Access::read;
  }
}
// The rows whose first operand is a curve register they write (vm/kernel.cpp calls target() on it).
inline bool writes_first_curve(Op op) {
  switch (op) {
    case Op::CLC_C: case Op::MOV_CMII: case Op::MOV_CCII: case Op::MOV_CIR: case Op::MOV_CIN: case Op::MOV_CIIR:
    case Op::DDY_CM: case Op::GPC_CVVV: case Op::GPB_CCVV: return true;
    default: return false;
  }
}
inline bool writes_r0_implicitly(Op op) { return op == Op::QLC_C || op == Op::QDC_C || op == Op::QAC_C; }
inline bool ends_flow(Op op) { return op == Op::END || op == Op::JMP_L || op == Op::RTS || op == Op::END_N; }

inline std::string_view slot_kind_name(const Resolved& r) {
  if (r.plain_constant) return "immediate";
  switch (r.operand.mode) {
    case Mode::immediate: return "immediate";
    case Mode::reg: return "register";
    case Mode::memory: return "memory";
    case Mode::curve: return "curve";
    case Mode::flag: return "flag";
    case Mode::code: return "label";
    case Mode::absent: break;
  }
  return "?";
}

class Assembler {
 public:
  explicit Assembler(const Options& options) : options_(options) {
    if (!options_.read_file) options_.read_file = read_whole_file;
  }

  Result run(std::string_view source, const std::string& file_name) {
    // Typical sources have a line per ~25 bytes and an instruction word per ~8: growing these by
    // doubling would copy them and touch twice the memory.
    statements_.reserve(source.size() / 24 + 16);
    symbol_index_.reserve(source.size() / 256 + 16);
    program_.code.reserve(source.size() / 8 + 16);
    program_.lines.reserve(source.size() / 24 + 16);
    instruction_start_.reserve(source.size() / 8 + 16);
    load(source, {}, file_name, 0);
    lay_out();
    Result result;
    std::stable_sort(diagnostics_.begin(), diagnostics_.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (auto& [seq, d] : diagnostics_) result.diagnostics.push_back(std::move(d));
    if (options_.listing) result.listing = listing();
    if (error_count_ == 0) result.program = std::move(program_);
    return result;
  }

 private:
  void report_file_error(const std::string& file, std::string message) {
    diagnostics_.push_back({0, Diagnostic{Diagnostic::Severity::error, file, 0, 0, std::move(message), {}}});
    ++error_count_;
  }

  Options options_;
  std::deque<SourceFile> files_;
  std::vector<uint32_t> include_stack_;
  std::vector<Statement> statements_;
  detail::Syntax syntax_;
  std::vector<std::pair<uint64_t, Diagnostic>> diagnostics_;  // (source order key, diagnostic)
  size_t error_count_ = 0;

  std::vector<Symbol> symbols_;
  std::unordered_map<std::string_view, uint32_t> symbol_index_;
  // DIM DIO FPL NCR SIL WOR, then the register declarations SFZ SCZ SLK SRA SMT SHX: the statement declaring each.
  std::array<uint32_t, 12> declaration_{kNone, kNone, kNone, kNone, kNone, kNone, kNone, kNone, kNone, kNone, kNone, kNone};
  bool loc_mode_ = false;

  object::Program program_;
  std::vector<uint8_t> instruction_start_;  // per code word
  std::vector<Fixup> fixups_;
  std::vector<DataItem> data_;
  std::vector<uint32_t> pending_labels_;
  std::vector<std::pair<uint32_t, uint32_t>> pending_blocks_;  // (kernel, statement)
  uint32_t org_statement_ = kNone;
  uint32_t entry_statement_ = kNone;
  std::map<std::string, uint32_t> file_ids_;

  // Per-statement output, for the listing.
  struct Placed {
    uint32_t code_begin = 0, code_end = 0;
    uint32_t data = kNone;
  };
  std::vector<Placed> placed_;

  // Layout state for the warnings.
  uint32_t open_block_ = 0, open_block_statement_ = kNone;
  uint32_t flow_ended_at_ = kNone;  // statement of the END/JMP/RTS after which no label has come yet
  Op flow_ended_by_ = Op::END;
  uint32_t last_instruction_ = kNone;  // statement of the last instruction emitted, and whether it ends the flow
  bool last_ends_flow_ = false;
  bool unreachable_ = false;  // in a stretch of code that no label or block reaches
  // Checked once the layout is known (finish): STA masks against the blocks, constant jump targets.
  struct Pending {
    uint32_t statement, column, value;
  };
  std::vector<Pending> sta_masks_, code_constants_;
  uint32_t r0_set_at_ = kNone;      // statement whose R(0) value has not been overwritten by the program
  uint32_t r0_clobbered_at_ = kNone, r0_clobbered_column_ = 0;
  struct Location {
    bool present = false;
    std::string file;
    uint32_t line = 0, column = 0;
  } loc_;

  // ---- diagnostics ----

  void diagnose(Diagnostic::Severity severity, uint32_t statement, uint32_t column, std::string message);
  void error(uint32_t statement, uint32_t column, std::string message) { diagnose(Diagnostic::Severity::error, statement, column, std::move(message)); }
  void warning(uint32_t statement, uint32_t column, std::string message) { diagnose(Diagnostic::Severity::warning, statement, column, std::move(message)); }
  std::string where(uint32_t statement) const;

  // ---- pass 1: load ----

  struct Arenas {
    size_t nodes, operands, steps;
  };
  Arenas arenas() const { return {syntax_.nodes.size(), syntax_.operands.size(), syntax_.steps.size()}; }
  void truncate(const Arenas& a);

  void load(std::string_view source, std::string owned, const std::string& name, int depth);

  // Records what a freshly parsed statement defines or pulls in.
  void collect(uint32_t index, int depth);

  // Finds a file named by INCLUDE/DATAFILE/DY10FILE: next to the including file, then in each -I directory.
  std::optional<std::pair<std::string, std::string>> find_file(uint32_t statement, std::string_view name, uint32_t column);

  std::optional<std::string_view> string_argument(uint32_t statement, size_t k, const char* what);

  void include(uint32_t index, int depth);

  // ---- expressions ----

  std::optional<int64_t> evaluate(const Expr& e, uint32_t statement, Context context);

  std::optional<int64_t> overflow(uint32_t statement, uint32_t column);

  // The number an EQU name stands for in an expression.
  std::optional<int64_t> constant_symbol(std::string_view name, uint32_t statement, uint32_t column);

  // EQU and DEF values, evaluated on first use so they may be defined after they are used.
  std::optional<uint32_t> symbol_value(uint32_t index);

  // A 32-bit operand word from a value, warning when it does not fit.
  uint32_t word_of(int64_t v, uint32_t statement, uint32_t column);

  // ---- pass 2: layout and encoding ----

  uint32_t config_value(size_t k, uint32_t fallback, int64_t lo, int64_t hi, const char* why);

  // SFZ/SCZ/SLK/SRA/SMT/SHX R(i) or name (a DEF): the register a motion declaration binds; 0 (none) when undeclared or wrong.
  uint32_t declared_register(Directive d, const char* example);

  void lay_out();

  uint32_t address() const { return program_.code_origin + 4 * static_cast<uint32_t>(program_.code.size()); }

  void place(uint32_t index);

  void directive(uint32_t index);

  std::optional<int64_t> single_value(uint32_t index, const char* example);

  void begin_block(uint32_t index);

  void org(uint32_t index);

  void entry(uint32_t index);

  std::optional<uint32_t> data_address(uint32_t index, const OperandSyntax& op);

  void add_data(uint32_t index, uint32_t address, std::vector<uint32_t> words);

  void data(uint32_t index);

  static bool parse_integer(std::string_view text, int64_t& out);

  // What DATAFILE and DY10FILE start with: the data address and the file name, each nullopt after its error.
  struct FileOperands {
    std::optional<uint32_t> at;
    std::optional<std::string_view> name;
  };

  // nullopt (after `usage`) when the statement does not have `count` operands; `what` names the file in errors.
  std::optional<FileOperands> file_operands(uint32_t index, size_t count, const char* usage, const char* what);

  void data_file(uint32_t index);

  void dy10_file(uint32_t index);

  void loc(uint32_t index);

  // ---- instructions ----

  std::optional<Resolved> resolve(const OperandSyntax& op, uint32_t index);

  std::optional<Resolved> fail_operand(uint32_t index, uint32_t column, std::string message);

  std::optional<Resolved> memory_operand(int64_t address, uint32_t index, uint32_t column, std::string_view name);

  std::optional<Resolved> resolve_name(std::string_view name, uint32_t index, uint32_t column, bool labels_allowed);

  bool accepts(char letter, const Resolved& r);

  void assemble_instruction(uint32_t index);

  // What the VM would fault on and the source already shows: a write to Kk.C, TIC k outside block k, a
  // constant memory range that does not cover whole words; STA masks and jump targets are noted for finish().
  bool check_statically(const isa::Instruction& in, const isa::Row& row, std::span<const OperandSyntax> ops,
                        const std::array<Resolved, isa::kMaxOperands>& resolved, uint32_t index);

  // STA masks and constant jump targets, against the blocks and the instruction boundaries of the whole program.
  void check_layout();

  void no_matching_row(uint32_t index, const std::array<Resolved, isa::kMaxOperands>& resolved, size_t count);

  // Computes a compound operand into R(0): MOV R(0),base then ADD/MUL R(0),constant per step.
  bool expand(const OperandSyntax& op, uint32_t index);

  void note_r0_read(uint32_t index);

  // Linear scan over source order (branches ignored) for the R(0) clobber warning.
  void track_r0(const isa::Instruction& in, uint32_t index);

  void emit(const isa::Instruction& in, uint32_t index, uint32_t label);

  void record_line(uint32_t here, const Statement& st);
  const std::string* last_file_name_ = nullptr;
  std::string last_file_copy_;
  uint32_t last_file_id_ = 0;

  void end_block(uint32_t kernel, uint32_t index);

  // ---- after the last statement ----

  void finish();

  // Sorted, overlap-checked, merged into maximal segments.
  void build_memory();

  // Files are numbered by first use in address order, so the same line table always encodes the same way.
  void canonical_files();

  // ---- listing ----

  std::string listing() const;
};

}  // namespace vepro::assembler::pass
