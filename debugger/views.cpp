// Text and JSON renderings of the machine state for the debugger's dump commands; nothing host-dependent.
#include "debugger/views.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "isa/isa.h"
#include "peripherals/plc.h"

namespace vepro::debugger {

namespace {

// "1 instruction", "3 instructions".
std::string count(uint64_t n, const std::string& noun) { return std::to_string(n) + " " + noun + (n == 1 ? "" : "s"); }

std::string padded(std::string s, size_t width) {
  if (s.size() < width) s.append(width - s.size(), ' ');
  return s;
}

std::string trimmed(const std::string& s) {
  size_t b = s.find_first_not_of(" \t");
  return b == std::string::npos ? "" : s.substr(b);
}

const periph::Curve& curve_of(Session& session, int kernel, const CurveName& name) {
  int k = name.kernel.value_or(kernel);
  if (k < 0 || k >= session.machine().kernel_count()) throw std::invalid_argument("kernel " + std::to_string(k) + " does not exist");
  const periph::RegisterFile& regs = registers_of(session.machine(), k);
  if (name.index >= regs.curve_count())
    throw std::invalid_argument("C(" + std::to_string(name.index) + ") is beyond NCR " + std::to_string(regs.curve_count()));
  const periph::Curve& c = regs.c(name.index);
  if (name.axis && !c.has_axis(name.axis))
    throw std::invalid_argument("C(" + std::to_string(name.index) + ") has no axis " + std::to_string(name.axis));
  return c;
}

std::vector<int> axes_of(const periph::Curve& c, int only) {
  std::vector<int> axes;
  for (int a = 1; a <= periph::kMaxAxis; ++a)
    if (c.has_axis(a) && (only == 0 || a == only)) axes.push_back(a);
  return axes;
}

std::string point_text(const periph::Curve& c, const std::vector<int>& axes, size_t i) {
  std::string s = "(";
  for (size_t j = 0; j < axes.size(); ++j)
    s += (j ? " " : "") + periph::axis_name(axes[j]) + "=" + std::to_string(c.at(axes[j], i));
  return s + ")";
}

std::string curve_title(const CurveName& name) {
  std::string s = name.kernel ? "K" + std::to_string(*name.kernel) + "." : "";
  return s + "C(" + std::to_string(name.index) + (name.axis ? "." + std::to_string(name.axis) : "") + ")";
}

// A character plot of the first two axes: '*' a point, 'o' the first point of a piece.
std::string plot(const periph::Curve& c, const std::vector<int>& axes) {
  constexpr int kWidth = 64, kHeight = 20;
  if (axes.size() < 2 || c.length() == 0) return "  (a plot needs two axes and points)\n";
  auto [x_lo, x_hi] = std::minmax_element(c.axis(axes[0]).begin(), c.axis(axes[0]).end());
  auto [y_lo, y_hi] = std::minmax_element(c.axis(axes[1]).begin(), c.axis(axes[1]).end());
  int64_t xl = *x_lo, xs = std::max<int64_t>(1, int64_t{*x_hi} - xl), yl = *y_lo, ys = std::max<int64_t>(1, int64_t{*y_hi} - yl);
  std::vector<std::string> grid(kHeight, std::string(kWidth, ' '));
  auto cell = [&](size_t i, char mark) {
    int64_t col = (int64_t{c.at(axes[0], i)} - xl) * (kWidth - 1) / xs;
    int64_t row = (kHeight - 1) - (int64_t{c.at(axes[1], i)} - yl) * (kHeight - 1) / ys;
    grid[static_cast<size_t>(row)][static_cast<size_t>(col)] = mark;
  };
  for (size_t i = 0; i < c.length(); ++i) cell(i, '*');
  for (uint32_t s : c.piece_starts()) cell(s, 'o');
  std::string out = "  " + periph::axis_name(axes[1]) + " " + std::to_string(*y_hi) + "\n";
  for (const std::string& row : grid) out += "  |" + row + "\n";
  out += "  +" + std::string(kWidth, '-') + "\n  " + periph::axis_name(axes[1]) + " " + std::to_string(*y_lo) + ", " +
         periph::axis_name(axes[0]) + " " + std::to_string(*x_lo) + ".." + std::to_string(*x_hi) + "\n";
  return out;
}

}  // namespace

namespace {

// The instruction a kernel faulted at, when it did.
std::optional<size_t> fault_index(Session& session, int kernel) {
  const auto& fault = session.machine().kernel(kernel).fault();
  return fault ? session.machine().code().index_of(fault->pc) : std::nullopt;
}

}  // namespace

std::string location_text(Session& session, int kernel) {
  std::optional<size_t> pc = session.stepper().upcoming(kernel);
  std::string head = "kernel " + std::to_string(kernel);
  const vm::Code& code = session.machine().code();
  if (!pc) {
    std::optional<size_t> faulted = fault_index(session, kernel);
    if (!faulted) return head + ": " + std::string(state_name(session.stepper().state(kernel))) + ", no instruction to run\n";
    uint32_t address = code.address(*faulted);
    head += " faulted at " + hex_address(address);
    if (std::string label = session.symbols().label_of(address); !label.empty()) head += " <" + label + ">";
    if (std::string where = session.symbols().where(address); !where.empty()) head += " " + where;
    std::string out = head + ": " + code.text(*faulted) + ": " + session.machine().kernel(kernel).fault()->what + "\n";
    if (const object::LineEntry* e = session.symbols().line_of(address))
      if (auto text = session.symbols().source_text(*e)) out += "  " + std::to_string(e->line) + " | " + trimmed(*text) + "\n";
    return out;
  }
  if (*pc >= code.size()) return head + " ran past the end of the code\n";
  uint32_t address = code.address(*pc);
  head += " at " + hex_address(address);
  if (std::string label = session.symbols().label_of(address); !label.empty()) head += " <" + label + ">";
  if (std::string where = session.symbols().where(address); !where.empty()) head += " " + where;
  std::string out = head + ": " + code.text(*pc) + "\n";
  if (const object::LineEntry* e = session.symbols().line_of(address))
    if (auto text = session.symbols().source_text(*e)) out += "  " + std::to_string(e->line) + " | " + trimmed(*text) + "\n";
  return out;
}

nlohmann::json kernels_json(Session& session) {
  nlohmann::json list = nlohmann::json::array();
  for (int k = 0; k < session.machine().kernel_count(); ++k) {
    const vm::Kernel& kernel = session.machine().kernel(k);
    nlohmann::json j{{"kernel", k},
                     {"state", state_name(session.stepper().state(k))},
                     {"block", k == 0 || session.machine().code().block(k).has_value()},
                     {"instructions", kernel.steps()},
                     {"call_depth", kernel.call_stack().size()},
                     {"selected", k == session.kernel()}};
    std::optional<size_t> pc = session.stepper().upcoming(k);
    if (!pc) pc = fault_index(session, k);  // a faulted kernel: the instruction that faulted
    if (pc && *pc < session.machine().code().size()) {
      uint32_t address = session.machine().code().address(*pc);
      j["pc"] = address;
      j["label"] = session.symbols().label_of(address);
      j["source"] = session.symbols().where(address);
      j["instruction"] = session.machine().code().text(*pc);
    }
    if (kernel.fault()) j["fault"] = kernel.fault()->message();
    list.push_back(std::move(j));
  }
  return list;
}

std::string kernels_text(Session& session) {
  // One row of cells per kernel the program uses; each column as wide as its widest cell.
  std::vector<nlohmann::json> rows;
  std::vector<std::vector<std::string>> cells;
  for (const nlohmann::json& j : kernels_json(session)) {
    if (!j["block"].get<bool>() && j["instructions"].get<uint64_t>() == 0) continue;  // a kernel the program never uses
    std::vector<std::string> row{"k" + std::to_string(j["kernel"].get<int>()), j["state"].get<std::string>()};
    if (j.contains("pc"))
      for (const char* key : {"label", "source", "instruction"}) row.push_back(j[key].get<std::string>());
    row.insert(row.begin() + 2, j.contains("pc") ? hex_address(j["pc"].get<uint32_t>()) : "-");
    row.resize(6);
    rows.push_back(j);
    cells.push_back(std::move(row));
  }
  std::vector<size_t> width(6, 0);
  for (const auto& row : cells)
    for (size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  std::string out;
  for (size_t r = 0; r < rows.size(); ++r) {
    const nlohmann::json& j = rows[r];
    out += j["selected"].get<bool>() ? "* " : "  ";
    for (size_t c = 0; c < cells[r].size(); ++c) out += padded(cells[r][c], width[c]) + "  ";
    out += count(j["instructions"].get<uint64_t>(), "instruction");
    if (j["call_depth"].get<size_t>()) out += ", call depth " + std::to_string(j["call_depth"].get<size_t>());
    out += "\n";
    if (j.contains("fault")) out += "      fault: " + j["fault"].get<std::string>() + "\n";
  }
  return out;
}

nlohmann::json regs_json(Session& session, int kernel, bool all) {
  const periph::RegisterFile& regs = registers_of(session.machine(), kernel);
  const std::vector<int32_t>& previous = session.previous_registers(kernel);
  const int dim = static_cast<int>(session.program().config.dim);
  nlohmann::json r = nlohmann::json::array();
  for (int i = 0; i < periph::kStatusRegister; ++i) {  // the registers regs_text shows
    if (!all && i > dim && regs.r(i) == 0 && previous[static_cast<size_t>(i)] == 0 && session.symbols().register_name(i).empty())
      continue;
    r.push_back({{"index", i}, {"name", session.symbols().register_name(i)}, {"value", regs.r(i)},
                 {"changed", regs.r(i) != previous[static_cast<size_t>(i)]}});
  }
  nlohmann::json flags = nlohmann::json::object();
  for (size_t f = 0; f < std::size(isa::kFlagNames); ++f) flags[std::string(isa::kFlagNames[f])] = regs.flag(static_cast<periph::Flag>(f));
  periph::PlcState plc = session.machine().plc().state();
  nlohmann::json curves = nlohmann::json::array();
  for (int i = 0; i < regs.curve_count(); ++i)
    if (regs.c(i).axes() != 0)
      curves.push_back({{"index", i}, {"summary", curve_summary(regs.c(i))}, {"points", regs.c(i).length()}});
  nlohmann::json stack = nlohmann::json::array();  // as `bt`: the next instruction, then each JSR still to return
  for (const Frame& f : session.call_stack(kernel))
    stack.push_back({{"address", f.address}, {"label", f.label}, {"where", f.where}});
  return {{"kernel", kernel},
          {"R", r},
          {"stack", stack},
          {"S", regs.status()},
          {"flags", flags},
          {"P", {{"word", session.machine().plc().word()}, {"spindle_rpm", plc.spindle_rpm}, {"clockwise", plc.clockwise},
                 {"coolant", plc.coolant}, {"tool", plc.tool}}},
          {"C", curves}};
}

std::string regs_text(Session& session, int kernel, bool all) {
  const periph::RegisterFile& regs = registers_of(session.machine(), kernel);
  const std::vector<int32_t>& previous = session.previous_registers(kernel);
  const int dim = static_cast<int>(session.program().config.dim);
  std::string out = "kernel " + std::to_string(kernel) + " (" + std::string(state_name(session.stepper().state(kernel))) +
                    "), " + count(session.machine().kernel(kernel).steps(), "instruction") + "; '*' changed by the last command\n";
  std::vector<int> shown;
  size_t name_width = 8;  // the names' column fits the longest DEF name shown
  for (int i = 0; i < periph::kStatusRegister; ++i) {
    const std::string& name = session.symbols().register_name(i);
    bool changed = regs.r(i) != previous[static_cast<size_t>(i)];
    if (!all && i > dim && regs.r(i) == 0 && !changed && name.empty()) continue;
    shown.push_back(i);
    name_width = std::max(name_width, name.size());
  }
  for (int i : shown) {
    char value[48];
    std::snprintf(value, sizeof value, " = %11d  0x%08x", regs.r(i), static_cast<uint32_t>(regs.r(i)));
    out += padded("R(" + std::to_string(i) + ")", 8) + " " + padded(session.symbols().register_name(i), name_width) + value +
           (regs.r(i) != previous[static_cast<size_t>(i)] ? " *" : "") + "\n";
  }
  out += "S        = " + hex_address(regs.status());
  for (size_t f = 0; f < std::size(isa::kFlagNames); ++f)
    out += " " + std::string(isa::kFlagNames[f]) + "=" + (regs.flag(static_cast<periph::Flag>(f)) ? "1" : "0");
  if (regs.status() != static_cast<uint32_t>(previous[periph::kStatusRegister])) out += " *";
  out += "\nP        = " + hex_address(session.machine().plc().word()) + "  " + periph::describe_plc(session.machine().plc().state()) +
         (kernel ? " (the DCU's, kernel 0's)" : "") + "\n";
  for (int i = 0; i < regs.curve_count(); ++i)
    if (regs.c(i).axes() != 0) out += padded("C(" + std::to_string(i) + ")", 8) + " = " + curve_summary(regs.c(i)) + "\n";
  const auto& stack = session.machine().kernel(kernel).call_stack();
  if (!stack.empty()) {
    out += "calls   ";
    for (size_t ret : stack) out += " " + hex_address(session.machine().code().address(ret));
    out += " (return addresses, innermost last)\n";
  }
  return out;
}

nlohmann::json curve_json(Session& session, int kernel, const CurveName& name) {
  const periph::Curve& c = curve_of(session, kernel, name);
  std::vector<int> axes = axes_of(c, name.axis);
  nlohmann::json j{{"curve", curve_title(name)}, {"kernel", name.kernel.value_or(kernel)}, {"points", c.length()},
                   {"pieces", c.piece_starts()}};
  nlohmann::json ax = nlohmann::json::object();
  for (int a : axes) {
    auto values = c.axis(a);
    nlohmann::json entry{{"axis", a}};
    if (!values.empty()) {
      auto [lo, hi] = std::minmax_element(values.begin(), values.end());
      entry["first"] = values.front(), entry["last"] = values.back(), entry["min"] = *lo, entry["max"] = *hi;
    }
    ax[periph::axis_name(a)] = entry;
  }
  j["axes"] = ax;
  return j;
}

std::string curve_text(Session& session, int kernel, const CurveName& name, bool with_plot) {
  const periph::Curve& c = curve_of(session, kernel, name);
  std::vector<int> axes = axes_of(c, name.axis);
  std::string out = curve_title(name) + " of kernel " + std::to_string(name.kernel.value_or(kernel)) + ": ";
  if (axes.empty()) return out + "empty\n";
  out += curve_summary(c);
  if (c.piece_count() > 1) {
    out += ", starting at";
    for (uint32_t s : c.piece_starts()) out += " " + std::to_string(s);
  }
  out += "\n";
  if (c.length() == 0) return out;
  out += "  first " + point_text(c, axes, 0) + "\n  last  " + point_text(c, axes, c.length() - 1) + "\n  box  ";
  for (int a : axes) {
    auto [lo, hi] = std::minmax_element(c.axis(a).begin(), c.axis(a).end());
    out += " " + periph::axis_name(a) + " " + std::to_string(*lo) + ".." + std::to_string(*hi);
  }
  out += "\n";
  if (with_plot) out += plot(c, axes);
  return out;
}

nlohmann::json mem_json(Session& session, uint32_t address, uint32_t count) {
  nlohmann::json words = nlohmann::json::array();
  for (uint32_t i = 0; i < count; ++i) {
    int64_t a = int64_t{address} + 4 * int64_t{i};
    words.push_back({{"address", a}, {"value", static_cast<int32_t>(session.machine().mmu().memory().word(a))}});
  }
  return words;
}

std::string mem_text(Session& session, uint32_t address, uint32_t count) {
  std::string out;
  // An EQU name for an address helps read tables (Rtab, Bcur).
  std::vector<const object::Symbol*> equs;
  for (const object::Symbol& s : session.program().symbols)
    if (s.kind == object::SymbolKind::equ) equs.push_back(&s);
  for (const nlohmann::json& w : mem_json(session, address, count)) {
    auto a = w["address"].get<uint32_t>();
    auto v = w["value"].get<int32_t>();
    std::string names;
    for (const object::Symbol* s : equs)
      if (s->value == a) names += (names.empty() ? "" : ",") + s->name;
    char line[96];
    std::snprintf(line, sizeof line, "%s %-8s 0x%08x %11d\n", hex_address(a).c_str(), names.c_str(), static_cast<uint32_t>(v), v);
    out += line;
  }
  return out;
}

std::string disasm_text(Session& session, int kernel, size_t before, size_t after) {
  const vm::Code& code = session.machine().code();
  std::optional<size_t> pc = session.stepper().upcoming(kernel);
  std::optional<size_t> faulted = fault_index(session, kernel);
  size_t centre = std::min(pc.value_or(faulted.value_or(session.machine().kernel(kernel).pc())), code.size() - 1);
  size_t first = centre > before ? centre - before : 0, last = std::min(code.size(), centre + after);
  std::string out;
  for (size_t i = first; i < last; ++i) {
    uint32_t address = code.address(i);
    bool breakpoint = std::any_of(session.breakpoints().begin(), session.breakpoints().end(),
                                  [&](const Breakpoint& b) { return b.address == address; });
    std::string label;
    for (const object::Symbol& s : session.program().symbols)
      if (s.kind == object::SymbolKind::label && s.value == address) label += s.name + ":";
    for (int k = 1; k < session.machine().kernel_count(); ++k)
      if (code.block(k) == i) label += "BGN " + std::to_string(k);
    std::string line = std::string(pc && i == *pc ? "=>" : faulted && i == *faulted ? "F>" : "  ") + (breakpoint ? "B " : "  ") + hex_address(address) + " " +
                       padded(label, 8) + " " + padded(code.text(i), 26);
    if (const object::LineEntry* e = session.symbols().line_of(address)) {
      line += " ; " + session.symbols().where(address);
      if (auto text = session.symbols().source_text(*e)) line += " | " + trimmed(*text);
    }
    out += line + "\n";
  }
  return out;
}

namespace {

nlohmann::json row_json(const periph::SetpointBlock& s, size_t i) {
  auto row = s.row(i);
  nlohmann::json j{{"index", i}, {"axes", std::vector<int32_t>(row.begin(), row.end())}, {"plc", s.plc[i]},
                   {"rapid", s.rapid(i)}};
  if (s.flags[i] & periph::kEvent) j["event"] = s.event[i];
  return j;
}

}  // namespace

nlohmann::json out_json(Session& session, size_t count) {
  const periph::SetpointBlock& s = session.output();
  nlohmann::json rows = nlohmann::json::array();
  for (size_t i = s.size() > count ? s.size() - count : 0; i < s.size(); ++i) rows.push_back(row_json(s, i));
  return {{"setpoints", s.size()}, {"rows", rows}};
}

// The text of out_json(...).dump(2), one row at a time: a million rows as one document took 1.3 GB.
void write_out_json(Session& session, size_t count, std::ostream& out) {
  const periph::SetpointBlock& s = session.output();
  out << "{\n  \"rows\": [";
  size_t first = s.size() > count ? s.size() - count : 0;
  for (size_t i = first; i < s.size(); ++i) {
    std::string row = row_json(s, i).dump(2);
    out << (i == first ? "\n    " : ",\n    ");
    for (char c : row) {
      out << c;
      if (c == '\n') out << "    ";  // two levels deeper, as inside the document
    }
  }
  out << (first < s.size() ? "\n  ]" : "]") << ",\n  \"setpoints\": " << s.size() << "\n}\n";
}

std::string out_text(Session& session, size_t count) {
  const periph::SetpointBlock& s = session.output();
  std::string out = vepro::debugger::count(s.size(), "setpoint") + " sent to the DCU";
  if (s.size() == 0) return out + "\n";
  size_t first = s.size() > count ? s.size() - count : 0;
  out += "; the last " + std::to_string(s.size() - first) + ":\n";
  for (size_t i = first; i < s.size(); ++i) {
    const nlohmann::json r = row_json(s, i);
    std::string line = padded("  #" + std::to_string(r["index"].get<size_t>()), 10);
    const auto axes = r["axes"].get<std::vector<int32_t>>();
    for (size_t a = 0; a < axes.size(); ++a)
      line += " " + periph::axis_name(static_cast<int>(a) + 1) + "=" + padded(std::to_string(axes[a]), 8);
    line += " P=" + hex_address(r["plc"].get<uint32_t>()) + (r["rapid"].get<bool>() ? " rapid" : " cut");
    if (r.contains("event")) line += " event=" + std::to_string(r["event"].get<int32_t>());
    out += line + "\n";
  }
  return out;
}

}  // namespace vepro::debugger
