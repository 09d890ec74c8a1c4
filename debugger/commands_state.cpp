// Debugger commands around the run: displays printed at every stop, x (memory and code words), source, save.
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "debugger/commands.h"
#include "debugger/views.h"

namespace vepro::debugger {

namespace {

constexpr int kMaxSourceDepth = 8;  // a file that sources itself ends here, not in a stack overflow

std::string trimmed(const std::string& s) {
  size_t b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t\r\n");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

std::string hex(uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "0x%08llx", static_cast<unsigned long long>(v));
  return buf;
}

// The word at a byte address: the memory image's, or the code section's (an encoded instruction word).
std::optional<uint32_t> code_word(const object::Program& p, uint64_t address) {
  if (address < p.code_origin || address >= p.code_end() || (address - p.code_origin) % 4) return std::nullopt;
  return p.code[(address - p.code_origin) / 4];
}

}  // namespace

void Debugger::show_displays(std::ostream& out) {
  for (const Display& d : displays_) {
    out << d.id << ": ";
    show_display(d, out);
  }
}

void Debugger::display(const std::string& args, std::ostream& out) {
  std::string text = trimmed(args);
  if (text.empty()) {
    if (displays_.empty()) out << "no displays\n";
    show_displays(out);
    return;
  }
  displays_.push_back(Display{next_display_++, text, Expression::parse(text, session_.symbols())});
  out << "display " << displays_.back().id << ": ";
  show_display(displays_.back(), out);
}

void Debugger::show_display(const Display& d, std::ostream& out) {
  out << d.text << " = ";
  try {
    out << d.expression.evaluate(session_.context()) << '\n';
  } catch (const std::exception& e) {
    out << "(" << e.what() << ")\n";
  }
}

void Debugger::undisplay(const std::string& args, std::ostream& out) {
  std::string text = trimmed(args);
  if (text == "all") {
    displays_.clear();
    out << "deleted every display\n";
    return;
  }
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos || text.size() > 9)
    throw std::invalid_argument("name one display by its number, or 'all'");
  int id = std::stoi(text);
  if (std::erase_if(displays_, [id](const Display& d) { return d.id == id; }) == 0)
    throw std::invalid_argument("no display " + text + " (display lists them)");
  out << "deleted display " << id << '\n';
}

// x/N[dxb] ADDR: GDB's examine. Words come from the memory image or, in the code section, the encoded
// instruction words (with the instruction that starts there).
void Debugger::examine(const std::string& args, std::ostream& out) {
  std::string text = trimmed(args);
  uint64_t count = 1;
  char format = 'x';
  if (text.starts_with("/")) {
    size_t end = text.find_first_of(" \t");
    std::string spec = text.substr(1, end == std::string::npos ? std::string::npos : end - 1);
    text = end == std::string::npos ? "" : trimmed(text.substr(end));
    size_t digits = spec.find_first_not_of("0123456789");
    std::string n = spec.substr(0, digits), f = digits == std::string::npos ? "" : spec.substr(digits);
    if (n.size() > 6) throw std::invalid_argument("the word count must be 1..65536");
    if (!n.empty()) count = std::stoull(n);
    if (f.size() > 1 || (f.size() == 1 && f.find_first_of("dxb") == std::string::npos))
      throw std::invalid_argument("'/" + spec + "': the format is d (decimal), x (hex) or b (bytes), after the count");
    if (!f.empty()) format = f[0];
  }
  if (count == 0 || count > 65536) throw std::invalid_argument("the word count must be 1..65536");
  if (text.empty()) throw std::invalid_argument("usage: x/N[dxb] ADDR");
  int64_t address;
  if (const object::Symbol* s = session_.symbols().find(text); s && s->kind != object::SymbolKind::def) address = s->value;
  else address = Expression::parse(text, session_.symbols()).evaluate(session_.context());
  if (address < 0 || address > UINT32_MAX) throw std::invalid_argument("address " + std::to_string(address) + " is outside 32 bits");
  if (address % 4) throw std::invalid_argument("address " + hex(static_cast<uint64_t>(address)) + " is not word aligned");
  const object::Program& p = session_.program();
  const vm::Code& code = session_.machine().code();
  for (uint64_t i = 0; i < count; ++i) {
    uint64_t a = static_cast<uint64_t>(address) + 4 * i;
    std::optional<uint32_t> word = code_word(p, a);
    std::optional<size_t> instruction = word && a <= UINT32_MAX ? code.index_of(static_cast<uint32_t>(a)) : std::nullopt;
    if (!word) {
      try {
        word = session_.machine().mmu().memory().word(static_cast<int64_t>(a));
      } catch (const std::exception& e) {
        if (i == 0) throw;
        out << hex(a) << "  (" << e.what() << ")\n";
        return;
      }
    }
    out << hex(a) << "  ";
    char value[48];
    if (format == 'd') std::snprintf(value, sizeof value, "%11d", static_cast<int32_t>(*word));
    else if (format == 'x') std::snprintf(value, sizeof value, "0x%08x", *word);
    else  // byte address order: the .vbin's little-endian words
      std::snprintf(value, sizeof value, "%02x %02x %02x %02x", *word & 0xff, *word >> 8 & 0xff, *word >> 16 & 0xff, *word >> 24);
    out << value;
    if (instruction) out << "  code: " << code.text(*instruction);
    else if (code_word(p, a)) out << "  code (an operand word)";
    out << '\n';
  }
}

void Debugger::source(const std::string& args, std::ostream& out) {
  std::string path = trimmed(args);
  if (path.empty()) throw std::invalid_argument("usage: source FILE");
  if (sourcing_ >= kMaxSourceDepth)
    throw std::invalid_argument("source files nest deeper than " + std::to_string(kMaxSourceDepth) + " (one sources itself?)");
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot read " + path);
  ++sourcing_;
  try {
    run_script(in, out);
  } catch (...) {
    --sourcing_;
    throw;
  }
  --sourcing_;
}

void Debugger::save(const std::string& args, std::ostream& out) {
  std::istringstream words(args);
  std::string what, path, extra;
  words >> what >> path >> extra;
  if (what != "breakpoints" || path.empty() || !extra.empty()) throw std::invalid_argument("usage: save breakpoints FILE");
  std::ostringstream text;
  text << "# breakpoints, watches and displays saved by vepro debug; `source` this file to set them again\n";
  for (const Breakpoint& b : session_.breakpoints()) text << "break " << b.spec << '\n';
  for (const Watch& w : session_.watches()) text << "kernel " << w.kernel << "\nwatch " << w.spec << '\n';
  if (!session_.watches().empty()) text << "kernel " << session_.kernel() << '\n';
  for (const Display& d : displays_) text << "display " << d.text << '\n';
  std::ofstream file(path, std::ios::trunc);
  if (!(file << text.str())) throw std::invalid_argument("cannot write " + path);
  auto things = [](size_t n, const char* one, const char* many) { return std::to_string(n) + " " + (n == 1 ? one : many); };
  out << "saved " << things(session_.breakpoints().size(), "breakpoint", "breakpoints") << ", "
      << things(session_.watches().size(), "watch", "watches") << " and " << things(displays_.size(), "display", "displays")
      << " to " << path << '\n';
}

}  // namespace vepro::debugger
