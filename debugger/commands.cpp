// Parsing and running debugger commands; `help` is generated from the same table that dispatches.
#include "debugger/commands.h"

#include <algorithm>
#include <cctype>
#include <sstream>
#include <stdexcept>

#include "debugger/views.h"

namespace vepro::debugger {

namespace {

std::vector<std::string> words(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

std::string trimmed(const std::string& s) {
  size_t b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t\r\n");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

// Removes a "--json" word; true when it was there.
bool take_json(std::vector<std::string>& args) {
  auto it = std::find(args.begin(), args.end(), "--json");
  if (it == args.end()) return false;
  args.erase(it);
  return true;
}

uint64_t count_of(const std::vector<std::string>& args, size_t i, uint64_t fallback, const char* what) {
  if (args.size() <= i) return fallback;
  size_t used = 0;
  uint64_t n = 0;
  bool digits = !args[i].empty() && std::isdigit(static_cast<unsigned char>(args[i][0]));
  try {
    n = std::stoull(args[i], &used, 0);
  } catch (const std::out_of_range&) {
    if (digits) throw std::invalid_argument(std::string(what) + " " + args[i] + " is too large (at most " +
                                            std::to_string(UINT64_MAX) + ")");
    used = 0;
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != args[i].size() || !digits)
    throw std::invalid_argument(std::string(what) + " must be a non-negative number, not '" + args[i] + "'");
  return n;
}

void no_more(const std::vector<std::string>& args, size_t allowed) {
  if (args.size() > allowed) throw std::invalid_argument("unexpected '" + args[allowed] + "'");
}

}  // namespace

const std::vector<Debugger::Command>& Debugger::table() {
  static const std::vector<Command> commands{
      {"help", "h", "[COMMAND]", "list the commands, or explain one", &Debugger::help},
      {"step", "s", "[N]", "execute N instructions (default 1) of the selected kernel; other kernels run while it cannot",
       &Debugger::step},
      {"next", "n", "[N]", "as step, but a JSR runs until it returns", &Debugger::next},
      {"continue", "c", "", "run until a breakpoint, a watch, a fault or the end", &Debugger::resume},
      {"until", "u", "LOCATION", "run until the selected kernel reaches LOCATION (a label, file:line or address)",
       &Debugger::until},
      {"backstep", "bs", "[N]", "undo the selected kernel's last N instructions (default 1), DCU output included",
       &Debugger::backstep},
      {"restart", "", "", "back to the start of the program (breakpoints and watches stay)", &Debugger::restart},
      {"break", "b", "[LOCATION] [if EXPR] | --json",
       "stop before LOCATION (label, file:line, address) is executed, when EXPR holds; no argument lists them",
       &Debugger::brk},
      {"watch", "w", "[Kk.]REGISTER|FLAG|@ADDR|C(i) | --json",
       "stop when a register, flag, memory word or curve changes (in the selected kernel, or kernel k); no argument lists them",
       &Debugger::watch},
      {"delete", "d", "ID|all", "delete a breakpoint or watch", &Debugger::remove},
      {"kernel", "k", "N", "select kernel N: step and the views follow it", &Debugger::kernel},
      {"kernels", "", "[--json]", "every kernel's state, next instruction and instruction count", &Debugger::kernels},
      {"regs", "r", "[all] [--json]", "R registers ('*' changed), S flags by name, P decoded, curve registers",
       &Debugger::regs},
      {"curve", "", "[Kk.]C(i[.n]) [plot] [--json]", "a curve register: axes, length, first/last points, bounding box",
       &Debugger::curve},
      {"mem", "m", "ADDR [N] [--json]", "N memory words (default 1) from a byte address or EQU name, hex and decimal",
       &Debugger::mem},
      {"disasm", "l", "[N]", "N instructions (default 8) from the selected kernel's next one, 3 before, with source",
       &Debugger::disasm},
      {"print", "p", "EXPR [--json]", "evaluate an expression in the selected kernel (see docs/reference/debugger.md)",
       &Debugger::print},
      {"out", "o", "[N] [--json]", "the last N setpoints (default 5) sent to the DCU", &Debugger::output},
      {"trace", "", "on FILE | off", "write one line per executed instruction with what it changed", &Debugger::trace},
      {"where", "", "", "the selected kernel's next instruction", &Debugger::where},
      {"display", "", "[EXPR]", "print EXPR (in the selected kernel) after every stop; no argument prints them all",
       &Debugger::display},
      {"undisplay", "", "ID|all", "stop displaying an expression", &Debugger::undisplay},
      {"x", "", "/N[dxb] ADDR", "N words (default 1) of memory or code from ADDR: d decimal, x hex (default), b bytes",
       &Debugger::examine},
      {"source", "", "FILE", "run the commands of FILE, echoed as in a script", &Debugger::source},
      {"save", "", "breakpoints FILE", "write the breakpoints, watches and displays as commands that `source` reads",
       &Debugger::save},
      {"finish", "fin", "", "run until the selected kernel returns from its current subroutine", &Debugger::finish},
      {"reverse-continue", "rc", "", "go back to the previous breakpoint or watch change of the selected kernel",
       &Debugger::reverse},
      {"bt", "", "", "the selected kernel's call stack with source lines", &Debugger::backtrace},
      {"set", "", "REGISTER = EXPR | mem ADDR = EXPR | flag FLAG [= 0|1]",
       "change a register, memory word or flag of the selected kernel (backstep keeps it)", &Debugger::set},
      {"jump", "", "LOCATION", "move the selected kernel's next instruction to LOCATION", &Debugger::jump},
      {"quit", "q", "", "leave the debugger", &Debugger::quit},
  };
  return commands;
}

std::vector<std::string> Debugger::completions(const std::string& line, size_t word_start) const {
  word_start = std::min(word_start, line.size());
  const std::string word = line.substr(word_start);
  std::vector<std::string> words;
  if (line.find_first_not_of(" \t") >= word_start) {
    for (const Command& c : table()) words.emplace_back(c.name);
  } else {
    for (const object::Symbol& s : session_.program().symbols) words.push_back(s.name);
    for (const char* w : {"EF", "LT", "ZF", "GT", "OF", "UF", "LI", "OE", "P", "S", "all", "if", "on", "off", "plot", "--json"})
      words.emplace_back(w);
  }
  std::erase_if(words, [&](const std::string& w) { return w.compare(0, word.size(), word) != 0; });
  std::sort(words.begin(), words.end());
  words.erase(std::unique(words.begin(), words.end()), words.end());
  return words;
}

std::string banner(Session& session) {
  const object::Program& p = session.program();
  return "vepro debug: " + std::to_string(session.machine().code().size()) + " instructions, " +
         std::to_string(p.blocks.size()) + " kernel blocks, DIM " + std::to_string(p.config.dim) +
         "; help lists the commands\n" + location_text(session, 0);
}

void Debugger::run_script(std::istream& in, std::ostream& out) {
  for (std::string line; std::getline(in, line);) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (line.back() == '\r') line.pop_back();
    out << "(vdb) " << line << '\n';
    if (!execute(line, out)) return;
  }
}

bool Debugger::execute(const std::string& line, std::ostream& out) {
  std::string text = trimmed(line);
  if (text.empty() || text[0] == '#') return true;
  size_t split = text.find_first_of(" \t");
  std::string name = text.substr(0, split), args = split == std::string::npos ? "" : trimmed(text.substr(split));
  if (name.starts_with("x/")) args = name.substr(1) + " " + args, name = "x";  // GDB's x/4x ADDR
  auto it = std::find_if(table().begin(), table().end(), [&](const Command& c) { return c.name == name || c.alias == name; });
  if (it == table().end()) {
    out << "error: unknown command '" << name << "' (help lists them)\n";
    ++errors_;
    return true;
  }
  try {
    (this->*it->run)(args, out);
  } catch (const std::exception& e) {  // a bad argument, a fault reading memory, a number out of range
    out << "error: " << it->name << ": " << e.what() << '\n';
    ++errors_;
  }
  return !quitting_;
}

void Debugger::report(const Stop& stop, std::ostream& out) {
  print_stop(stop, out);
  show_displays(out);
}

void Debugger::print_stop(const Stop& stop, std::ostream& out) {
  for (const std::string& note : stop.notes) out << note << '\n';
  switch (stop.reason) {
    case Stop::Reason::kEnded: {
      std::optional<vm::Fault> fault = session_.stepper().fault();
      vm::RunResult r = session_.stepper().result();
      out << "program ended" << (fault ? " with a fault" : "") << ": " << r.setpoints << " setpoints, instructions:";
      for (size_t k = 0; k < r.instructions.size(); ++k)
        if (k == 0 || r.instructions[k] > 0) out << " k" << k << '=' << r.instructions[k];
      out << '\n';
      if (fault) out << "fault: " << fault->message() << '\n';
      return;
    }
    case Stop::Reason::kFault: {
      const vm::Kernel& k = session_.machine().kernel(stop.kernel);
      out << "kernel " << stop.kernel << " faulted: " << k.fault()->message() << '\n';
      return;
    }
    default: out << location_text(session_, stop.kernel);
  }
}

uint32_t Debugger::location(const std::string& spec) const {
  const Symbols& symbols = session_.symbols();
  if (spec.empty()) throw std::invalid_argument("a location is needed: a label, file:line or a code address");
  if (std::isdigit(static_cast<unsigned char>(spec[0]))) {
    size_t used = 0;
    uint64_t a = 0;
    try {
      a = std::stoull(spec, &used, 0);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != spec.size() || a > UINT32_MAX) throw std::invalid_argument("'" + spec + "' is not an address");
    return static_cast<uint32_t>(a);
  }
  if (size_t colon = spec.rfind(':'); colon != std::string::npos) {
    std::string line = spec.substr(colon + 1);
    if (line.empty() || line.find_first_not_of("0123456789") != std::string::npos || line.size() > 9)
      throw std::invalid_argument("'" + spec + "': the line after ':' must be a number");
    return symbols.address_of_line(spec.substr(0, colon), static_cast<uint32_t>(std::stoul(line)));
  }
  const object::Symbol* s = symbols.find(spec);
  if (!s || s->kind != object::SymbolKind::label)
    throw std::invalid_argument("no label '" + spec + "'" + (s ? " (it is an EQU or DEF, not a code label)" : symbols.suggestion(spec)));
  return s->value;
}

void Debugger::help(const std::string& args, std::ostream& out) {
  std::vector<std::string> a = words(args);
  no_more(a, 1);
  for (const Command& c : table()) {
    if (!a.empty() && a[0] != c.name && a[0] != c.alias) continue;
    std::string head = std::string(c.name) + (c.alias.empty() ? "" : "|" + std::string(c.alias)) +
                       (c.arguments.empty() ? "" : (c.arguments[0] == '/' ? "" : " ") + std::string(c.arguments));
    out << "  " << head << std::string(head.size() < 44 ? 44 - head.size() : 1, ' ') << c.help << '\n';
    if (!a.empty()) return;
  }
  if (!a.empty()) throw std::invalid_argument("no command '" + a[0] + "'");
}

void Debugger::step(const std::string& args, std::ostream& out) {
  std::vector<std::string> a = words(args);
  no_more(a, 1);
  report(session_.step(count_of(a, 0, 1, "the count")), out);
}

void Debugger::next(const std::string& args, std::ostream& out) {
  std::vector<std::string> a = words(args);
  no_more(a, 1);
  report(session_.next(count_of(a, 0, 1, "the count")), out);
}

void Debugger::resume(const std::string& args, std::ostream& out) {
  no_more(words(args), 0);
  report(session_.resume(), out);
}

void Debugger::until(const std::string& args, std::ostream& out) {
  std::vector<std::string> a = words(args);
  if (a.empty()) throw std::invalid_argument("a location is needed: a label, file:line or a code address");
  no_more(a, 1);
  report(session_.until(location(a[0])), out);
}

void Debugger::backstep(const std::string& args, std::ostream& out) {
  std::vector<std::string> a = words(args);
  no_more(a, 1);
  uint64_t undone = session_.backstep(count_of(a, 0, 1, "the count"));
  const Undo& u = session_.last_undo();
  out << "undid " << undone << " instruction" << (undone == 1 ? "" : "s") << " of kernel " << session_.kernel();
  std::string others;
  for (size_t k = 0; k < u.by_kernel.size(); ++k)
    if (static_cast<int>(k) != session_.kernel() && u.by_kernel[k])
      others += (others.empty() ? "" : ", ") + std::to_string(u.by_kernel[k]) + " of kernel " + std::to_string(k);
  if (!others.empty()) out << " and " << others << " (run after it or while it waited)";
  if (u.interrupted) out << " (interrupted: the replay stopped early)";
  else if (u.at_start) out << " (back at the start)";
  out << "; " << session_.executed() << " executed in all, " << session_.output().size() << " setpoints\n";
  out << location_text(session_, session_.kernel());
  show_displays(out);
}

void Debugger::restart(const std::string& args, std::ostream& out) {
  no_more(words(args), 0);
  session_.restart();
  out << "restarted\n" << location_text(session_, session_.kernel());
  show_displays(out);
}

void Debugger::brk(const std::string& args, std::ostream& out) {
  std::vector<std::string> a = words(args);
  bool json = take_json(a);
  if (a.empty()) {
    nlohmann::json list = nlohmann::json::array();
    for (const Breakpoint& b : session_.breakpoints()) {
      nlohmann::json j{{"id", b.id}, {"spec", b.spec}, {"hits", b.hits}};
      if (b.address) j["address"] = *b.address;
      if (b.condition) j["condition"] = b.condition->text();
      list.push_back(j);
    }
    if (json) {
      out << list.dump(2) << '\n';
      return;
    }
    if (list.empty()) out << "no breakpoints\n";
    for (const Breakpoint& b : session_.breakpoints()) {
      out << "  " << b.id << "  " << b.spec;
      if (b.address) {
        std::string label = session_.symbols().label_of(*b.address), where = session_.symbols().where(*b.address);
        out << "  at " << hex_address(*b.address) << (label.empty() ? "" : " <" + label + ">") << (where.empty() ? "" : " " + where);
      }
      out << ", hit " << b.hits << " time" << (b.hits == 1 ? "" : "s") << '\n';
    }
    return;
  }
  // LOCATION, LOCATION if EXPR, or if EXPR: the keyword is the word "if".
  std::string text = trimmed(args);
  size_t keyword = text == "if" || text.starts_with("if ") ? 0
                   : text.ends_with(" if")                ? text.size() - 2
                   : text.find(" if ") != std::string::npos ? text.find(" if ") + 1
                                                            : std::string::npos;
  std::string where = trimmed(text.substr(0, keyword));
  std::optional<Expression> condition;
  if (keyword != std::string::npos) {
    std::string expr = trimmed(text.substr(keyword + 2));
    if (expr.empty()) throw std::invalid_argument("'if' needs a condition");
    condition = Expression::parse(expr, session_.symbols());
  }
  if (!where.empty() && words(where).size() != 1) throw std::invalid_argument("one location, then 'if EXPR'");
  std::optional<uint32_t> address;
  if (!where.empty()) address = location(where);
  const Breakpoint& b = session_.add_breakpoint(address, std::move(condition), text);
  out << "breakpoint " << b.id;
  if (b.address) {
    std::string where_text = session_.symbols().where(*b.address);
    out << " at " << hex_address(*b.address) << (where_text.empty() ? "" : " " + where_text);
  }
  if (b.condition) out << " if " << b.condition->text();
  out << '\n';
}

void Debugger::watch(const std::string& args, std::ostream& out) {
  std::vector<std::string> a = words(args);
  bool json = take_json(a);
  if (a.empty()) {
    nlohmann::json list = nlohmann::json::array();
    for (const Watch& w : session_.watches()) list.push_back({{"id", w.id}, {"spec", w.spec}, {"kernel", w.kernel}, {"value", w.value}});
    if (json) {
      out << list.dump(2) << '\n';
      return;
    }
    if (list.empty()) out << "no watches\n";
    for (const Watch& w : session_.watches())
      out << "  " << w.id << "  " << w.spec << " in kernel " << w.kernel << " = " << w.value << '\n';
    return;
  }
  std::string spec = trimmed(args);
  int kernel = session_.kernel();
  std::optional<CurveName> curve = parse_curve_name(spec);
  if (curve && curve->axis) throw std::invalid_argument("watch a whole curve register, C(i)");
  if (curve && curve->kernel) kernel = *curve->kernel, curve->kernel.reset();
  if (kernel >= session_.machine().kernel_count())
    throw std::invalid_argument("kernel " + std::to_string(kernel) + " does not exist");
  if (curve && curve->index >= static_cast<int>(session_.program().config.ncr))
    throw std::invalid_argument("C(" + std::to_string(curve->index) + ") is beyond NCR " +
                                std::to_string(session_.program().config.ncr) + ": the registers are C(0)..C(" +
                                std::to_string(session_.program().config.ncr - 1) + ")");
  auto added = [&]() -> const Watch& {
    if (curve) return session_.add_watch(kernel, *curve, spec);
    Expression e = Expression::parse(spec, session_.symbols());
    e.evaluate(session_.context());  // refuse what cannot be read now (a bad register or address)
    return session_.add_watch(kernel, std::move(e), spec);
  };
  const Watch& w = added();
  out << "watch " << w.id << ": " << w.spec << " in kernel " << w.kernel << " = " << w.value << '\n';
}

void Debugger::remove(const std::string& args, std::ostream& out) {
  std::vector<std::string> a = words(args);
  if (a.size() != 1) throw std::invalid_argument("name one breakpoint or watch by its number, or 'all'");
  if (a[0] == "all") {
    session_.remove_all();
    out << "deleted every breakpoint and watch\n";
    return;
  }
  int id = static_cast<int>(count_of(a, 0, 0, "the number"));
  if (!session_.remove(id)) throw std::invalid_argument("no breakpoint or watch " + a[0] + " (break and watch list them)");
  out << "deleted " << id << '\n';
}

void Debugger::kernel(const std::string& args, std::ostream& out) {
  std::vector<std::string> a = words(args);
  if (a.empty()) {
    out << "kernel " << session_.kernel() << " is selected\n";
    return;
  }
  no_more(a, 1);
  session_.select_kernel(static_cast<int>(count_of(a, 0, 0, "the kernel")));
  out << location_text(session_, session_.kernel());
}

void Debugger::kernels(const std::string& args, std::ostream& out) {
  std::vector<std::string> a = words(args);
  bool json = take_json(a);
  no_more(a, 0);
  out << (json ? kernels_json(session_).dump(2) + "\n" : kernels_text(session_));
}

void Debugger::regs(const std::string& args, std::ostream& out) {
  std::vector<std::string> a = words(args);
  bool json = take_json(a);
  bool all = !a.empty() && a[0] == "all";
  no_more(a, all ? 1 : 0);
  out << (json ? regs_json(session_, session_.kernel(), all).dump(2) + "\n" : regs_text(session_, session_.kernel(), all));
}

void Debugger::curve(const std::string& args, std::ostream& out) {
  std::vector<std::string> a = words(args);
  bool json = take_json(a);
  bool plot = a.size() == 2 && a[1] == "plot";
  if (a.empty() || a.size() > (plot ? 2u : 1u)) throw std::invalid_argument("usage: curve [Kk.]C(i[.n]) [plot] [--json]");
  std::optional<CurveName> name = parse_curve_name(a[0]);
  if (!name) throw std::invalid_argument("'" + a[0] + "' is not a curve register; write C(i), C(i.n) or Kk.C(i)");
  out << (json ? curve_json(session_, session_.kernel(), *name).dump(2) + "\n"
               : curve_text(session_, session_.kernel(), *name, plot));
}

void Debugger::mem(const std::string& args, std::ostream& out) {
  std::vector<std::string> a = words(args);
  bool json = take_json(a);
  if (a.empty()) throw std::invalid_argument("usage: mem ADDR [N]");
  no_more(a, 2);
  // A symbol names its address here (in expressions an EQU reads the word at it).
  int64_t address;
  if (const object::Symbol* s = session_.symbols().find(a[0])) address = s->value;
  else address = Expression::parse(a[0], session_.symbols()).evaluate(session_.context());
  uint64_t n = count_of(a, 1, 1, "the word count");
  if (address < 0 || address > UINT32_MAX) throw std::invalid_argument("address " + std::to_string(address) + " is outside 32 bits");
  if (n == 0 || n > 65536) throw std::invalid_argument("the word count must be 1..65536");
  out << (json ? mem_json(session_, static_cast<uint32_t>(address), static_cast<uint32_t>(n)).dump(2) + "\n"
               : mem_text(session_, static_cast<uint32_t>(address), static_cast<uint32_t>(n)));
}

void Debugger::disasm(const std::string& args, std::ostream& out) {
  std::vector<std::string> a = words(args);
  no_more(a, 1);
  out << disasm_text(session_, session_.kernel(), 3, count_of(a, 0, 8, "the count"));
}

void Debugger::print(const std::string& args, std::ostream& out) {
  std::string text = trimmed(args);
  bool json = text.ends_with(" --json");
  if (json) text = trimmed(text.substr(0, text.size() - 7));
  if (text.empty()) throw std::invalid_argument("usage: print EXPR");
  int64_t v = Expression::parse(text, session_.symbols()).evaluate(session_.context());
  if (json) {
    out << nlohmann::json{{"expression", text}, {"kernel", session_.kernel()}, {"value", v}}.dump() << '\n';
    return;
  }
  char hex[24];
  std::snprintf(hex, sizeof hex, "0x%llx", static_cast<unsigned long long>(v < 0 && v >= INT32_MIN ? static_cast<uint32_t>(v) : static_cast<uint64_t>(v)));
  out << text << " = " << v << " (" << hex << ")\n";
}

void Debugger::output(const std::string& args, std::ostream& out) {
  std::vector<std::string> a = words(args);
  bool json = take_json(a);
  no_more(a, 1);
  size_t n = count_of(a, 0, 5, "the count");
  if (json) write_out_json(session_, n, out);
  else out << out_text(session_, n);
}

void Debugger::trace(const std::string& args, std::ostream& out) {
  std::vector<std::string> a = words(args);
  if (a.size() == 1 && a[0] == "off") {
    session_.trace_off();
    out << "trace off\n";
    return;
  }
  if (a.size() != 2 || a[0] != "on") throw std::invalid_argument("usage: trace on FILE | trace off");
  session_.trace_on(a[1]);
  out << "tracing to " << a[1] << '\n';
}

void Debugger::where(const std::string& args, std::ostream& out) {
  no_more(words(args), 0);
  out << location_text(session_, session_.kernel());
}

void Debugger::quit(const std::string& args, std::ostream&) {
  no_more(words(args), 0);
  quitting_ = true;
}

}  // namespace vepro::debugger
