// The debugger's command language: one table of commands (name, arguments, help, handler) over a Session.
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "debugger/session.h"

namespace vepro::debugger {

// The first lines of every session: what was loaded and where kernel 0 starts.
std::string banner(Session& session);

class Debugger {
 public:
  explicit Debugger(Session& session) : session_(session) {}

  // Executes one command line, printing to `out`; a mistake in the command is explained there, never fatal.
  // Returns false for `quit`.
  bool execute(const std::string& line, std::ostream& out);
  // Batch mode: every non-blank line of `in`, echoed after the prompt "(vdb) " so that the transcript reads like
  // the session a person would see; stops at `quit`.
  void run_script(std::istream& in, std::ostream& out);
  // Tab completion: the command names (first word) or the program's names, flags and keywords (later words)
  // that begin with the word starting at `word_start` of `line`, sorted.
  std::vector<std::string> completions(const std::string& line, size_t word_start) const;
  // Commands refused so far (unknown, bad arguments): batch mode's exit status reports them.
  size_t errors() const { return errors_; }

  struct Command {
    std::string_view name;
    std::string_view alias;
    std::string_view arguments;
    std::string_view help;
    void (Debugger::*run)(const std::string& args, std::ostream& out);
  };

 private:
  void help(const std::string& args, std::ostream& out);
  void step(const std::string& args, std::ostream& out);
  void next(const std::string& args, std::ostream& out);
  void resume(const std::string& args, std::ostream& out);
  void until(const std::string& args, std::ostream& out);
  void backstep(const std::string& args, std::ostream& out);
  void restart(const std::string& args, std::ostream& out);
  void brk(const std::string& args, std::ostream& out);
  void watch(const std::string& args, std::ostream& out);
  void remove(const std::string& args, std::ostream& out);
  void kernel(const std::string& args, std::ostream& out);
  void kernels(const std::string& args, std::ostream& out);
  void regs(const std::string& args, std::ostream& out);
  void curve(const std::string& args, std::ostream& out);
  void mem(const std::string& args, std::ostream& out);
  void disasm(const std::string& args, std::ostream& out);
  void print(const std::string& args, std::ostream& out);
  void output(const std::string& args, std::ostream& out);
  void trace(const std::string& args, std::ostream& out);
  void where(const std::string& args, std::ostream& out);
  void quit(const std::string& args, std::ostream& out);
  // commands_state.cpp
  void display(const std::string& args, std::ostream& out);
  void undisplay(const std::string& args, std::ostream& out);
  void examine(const std::string& args, std::ostream& out);
  void source(const std::string& args, std::ostream& out);
  void save(const std::string& args, std::ostream& out);
  void show_displays(std::ostream& out);
  struct Display;
  void show_display(const Display& display, std::ostream& out);
  // commands_control.cpp
  void finish(const std::string& args, std::ostream& out);
  void reverse(const std::string& args, std::ostream& out);
  void backtrace(const std::string& args, std::ostream& out);
  void set(const std::string& args, std::ostream& out);
  void jump(const std::string& args, std::ostream& out);

  static const std::vector<Command>& table();
  size_t errors_ = 0;
  void report(const Stop& stop, std::ostream& out);  // the stop, then the displays
  // After step or next of kernel k, which had executed `before` instructions.
  void report_step(const Stop& stop, int k, uint64_t before, std::ostream& out);
  void print_stop(const Stop& stop, std::ostream& out);
  uint32_t location(const std::string& spec) const;

  Session& session_;
  bool quitting_ = false;
  struct Display {
    int id = 0;
    std::string text;
    Expression expression;
  };
  std::vector<Display> displays_;  // printed after every stop, in the selected kernel
  int next_display_ = 1;
  int sourcing_ = 0;               // nested `source` files
};

}  // namespace vepro::debugger
