// The debugger commands over a session's call stack and state edits: finish, bt, reverse-continue, set, jump.
#include <sstream>
#include <stdexcept>

#include "debugger/commands.h"
#include "debugger/views.h"
#include "isa/isa.h"

namespace vepro::debugger {

namespace {

std::string trimmed(const std::string& s) {
  size_t b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t\r\n");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

}  // namespace

void Debugger::finish(const std::string& args, std::ostream& out) {
  if (!trimmed(args).empty()) throw std::invalid_argument("unexpected '" + trimmed(args) + "'");
  report(session_.finish(), out);
}

void Debugger::reverse(const std::string& args, std::ostream& out) {
  if (!trimmed(args).empty()) throw std::invalid_argument("unexpected '" + trimmed(args) + "'");
  report(session_.reverse_continue(), out);
}

void Debugger::backtrace(const std::string& args, std::ostream& out) {
  if (!trimmed(args).empty()) throw std::invalid_argument("unexpected '" + trimmed(args) + "'");
  std::vector<Frame> frames = session_.call_stack(session_.kernel());
  if (frames.empty()) out << "kernel " << session_.kernel() << " has nothing to run\n";
  for (size_t i = 0; i < frames.size(); ++i)
    out << "#" << i << "  " << hex_address(frames[i].address) << (frames[i].label.empty() ? "" : " <" + frames[i].label + ">")
        << (frames[i].where.empty() ? "" : " " + frames[i].where) << '\n';
}

// set R(5) = 3 | set NAME = EXPR | set mem ADDR = EXPR | set flag ZF [= 0|1]; in the selected kernel.
void Debugger::set(const std::string& args, std::ostream& out) {
  std::string text = trimmed(args);
  size_t eq = text.find('=');
  std::string target = trimmed(text.substr(0, eq)), value_text = eq == std::string::npos ? "" : trimmed(text.substr(eq + 1));
  if (target.empty()) throw std::invalid_argument("usage: set REGISTER = EXPR | set mem ADDR = EXPR | set flag FLAG [= 0|1]");
  const int k = session_.kernel();
  auto value = [&] {
    if (value_text.empty()) throw std::invalid_argument("'" + target + "' needs '= VALUE'");
    return Expression::parse(value_text, session_.symbols()).evaluate(session_.context());
  };
  if (target.starts_with("flag ")) {
    std::string name = trimmed(target.substr(5));
    size_t f = 0;
    while (f < std::size(isa::kFlagNames) && isa::kFlagNames[f] != name) ++f;
    if (f == std::size(isa::kFlagNames)) throw std::invalid_argument("no flag '" + name + "' (EF LT ZF GT OF UF LI OE)");
    int64_t on = value_text.empty() ? 1 : value();
    if (on != 0 && on != 1) throw std::invalid_argument("a flag is 0 or 1");
    session_.set_flag(k, static_cast<periph::Flag>(f), on != 0);
    out << "kernel " << k << ": " << name << " = " << on << '\n';
    return;
  }
  if (target.starts_with("mem ")) {
    std::string where = trimmed(target.substr(4));
    int64_t address;
    if (const object::Symbol* s = session_.symbols().find(where)) address = s->value;  // as `mem`: the name's address
    else address = Expression::parse(where, session_.symbols()).evaluate(session_.context());
    if (address < 0 || address > UINT32_MAX) throw std::invalid_argument("address " + std::to_string(address) + " is outside 32 bits");
    int64_t v = value();
    if (v < INT32_MIN || v > UINT32_MAX) throw std::invalid_argument(std::to_string(v) + " does not fit a 32-bit word");
    session_.set_memory(static_cast<uint32_t>(address), static_cast<uint32_t>(v));
    out << "mem " << hex_address(static_cast<uint32_t>(address)) << " = " << static_cast<int32_t>(v) << '\n';
    return;
  }
  unsigned index = session_.symbols().register_index(target);
  int64_t v = value();
  if (v < INT32_MIN || v > INT32_MAX) throw std::invalid_argument(std::to_string(v) + " does not fit a register");
  session_.set_register(k, index, static_cast<int32_t>(v));
  const std::string& name = session_.symbols().register_name(static_cast<int>(index));
  out << "kernel " << k << ": R(" << index << ")" << (name.empty() ? "" : " " + name) << " = " << v << '\n';
}

void Debugger::jump(const std::string& args, std::ostream& out) {
  std::string spec = trimmed(args);
  if (spec.empty() || spec.find_first_of(" \t") != std::string::npos)
    throw std::invalid_argument("usage: jump LOCATION (a label, file:line or code address)");
  session_.jump(session_.kernel(), location(spec));
  out << location_text(session_, session_.kernel());
}

}  // namespace vepro::debugger
