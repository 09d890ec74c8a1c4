// DAP run control (continue, steps, step back, reverse continue, pause) and the events a stop sends.
#include <regex>

#include "debugger/dap/adapter.h"
#include "debugger/dap/arguments.h"

namespace vepro::debugger::dap {

namespace {

// A hit condition: "N" or "==N" (the Nth hit), ">=N", ">N", "%N" (every Nth); false when it does not hold.
bool hit_condition_holds(const std::string& condition, uint64_t hits) {
  static const std::regex form(R"(\s*(==|>=|>|%)?\s*(\d{1,18})\s*)");
  std::smatch m;
  if (!std::regex_match(condition, m, form)) throw RequestError("hit condition '" + condition + "': write N, >=N, >N or %N");
  const std::string op = m[1];
  const uint64_t n = std::stoull(m[2]);
  if (op == ">=") return hits >= n;
  if (op == ">") return hits > n;
  if (op == "%") return n != 0 && hits % n == 0;
  return hits == n;
}

}  // namespace

json Adapter::resume(const json& a) {
  kernel_of_thread(a);
  after_ = [this] { run([this] { return session().resume(); }, "breakpoint", true); };
  return {{"allThreadsContinued", true}};
}

// Where kernel k is, for line stepping: the file and line of its next instruction (0, 0 without one).
std::pair<uint32_t, uint32_t> Adapter::line_of(int k) {
  std::vector<Frame> frames = session().call_stack(k);
  const object::LineEntry* e = frames.empty() ? nullptr : session().symbols().line_of(frames[0].address);
  return e ? std::pair{e->file + 1, e->line} : std::pair{0u, 0u};
}

// Repeats a one-instruction step until the selected kernel is on another source line (a compound operand
// expands into several instructions of one line) or something else stops it.
Stop Adapter::by_line(const std::function<Stop()>& one) {
  const int k = session().kernel();
  const auto start = line_of(k);
  for (;;) {
    Stop stop = one();
    if (stop.reason != Stop::Reason::kDone || line_of(k) != start || start.second == 0) return stop;
    if (halting_) return Stop{Stop::Reason::kInterrupted, k, {"interrupted"}};
  }
}

json Adapter::next(const json& a) {
  kernel_of_thread(a);
  const bool line = string(a, "granularity", "line") != "instruction";
  after_ = [this, line] {
    auto one = [this] { return session().next(1); };
    run([this, one, line] { return line ? by_line(one) : one(); }, "step", false);
  };
  return json::object();
}

json Adapter::step_in(const json& a) {
  kernel_of_thread(a);
  const bool line = string(a, "granularity", "line") != "instruction";
  after_ = [this, line] {
    auto one = [this] { return session().step(1); };
    run([this, one, line] { return line ? by_line(one) : one(); }, "step", false);
  };
  return json::object();
}

json Adapter::step_out(const json& a) {
  const int k = kernel_of_thread(a);
  if (session().machine().kernel(k).call_stack().empty()) throw RequestError("kernel " + std::to_string(k) + " is not in a subroutine");
  after_ = [this] { run([this] { return session().finish(); }, "step", false); };
  return json::object();
}

json Adapter::step_back(const json& a) {
  const int k = kernel_of_thread(a);
  const bool by_line = string(a, "granularity", "line") != "instruction";
  // Refused before the response: a stepBack that answers success must be followed by a stopped event.
  if (!session().has_history(k))
    throw RequestError("kernel " + std::to_string(k) + " has executed no instruction: nothing to step back over");
  after_ = [this, by_line] {
    background([this, by_line] {
      const int k = session().kernel();
      // Back to the first instruction of the previous line: back until the line changes, on until it changes
      // again (one too far, unless at the start), then one step forward.
      const auto start = line_of(k);
      // Nothing further back (the kernel's first instruction of the session): it stands at the line's start.
      auto back = [this, k]() -> uint64_t {
        if (halting_ || session().last_undo().interrupted || !session().has_history(k)) return 0;
        return session().backstep(1);
      };
      uint64_t undone = session().backstep(1);
      if (by_line) {
        while (undone && line_of(k) == start) undone = back();
        const auto previous = line_of(k);
        while (undone && line_of(k) == previous) undone = back();
        if (undone && !halting_) session().step(1);
      }
      scopes_.clear();
      if (!quiet_) event("stopped", {{"reason", halting_ ? "pause" : "step"}, {"threadId", session().kernel()}, {"allThreadsStopped", true}}, true);
    });
  };
  return json::object();
}

json Adapter::reverse_continue(const json& a) {
  kernel_of_thread(a);
  after_ = [this] { run([this] { return session().reverse_continue(); }, "breakpoint", false); };
  return json::object();
}

json Adapter::pause(const json& a) {
  integer(a, "threadId", 0);
  // Answered at once; the command stops within an instruction and sends the stopped event. Stopped, there is
  // nothing to do.
  std::lock_guard lock(mutex_);
  if (running_) {
    halting_ = true;
    interrupt_ = true;
  }
  return json::object();
}

// The breakpoint of ours whose session hit count grew in the last run, if any.
Adapter::SourceBreakpoint* Adapter::hit_breakpoint(const std::vector<uint64_t>& before, int& session_id) {
  const std::vector<Breakpoint>& list = session().breakpoints();
  for (size_t i = 0; i < list.size() && i < before.size(); ++i) {
    if (list[i].hits == before[i]) continue;
    session_id = list[i].id;
    for (auto& [path, ours] : breakpoints_)
      for (SourceBreakpoint& b : ours)
        if (b.id == list[i].id) return &b;
  }
  return nullptr;
}

// Runs `command`; a log point prints and goes on, a hit condition that does not hold goes on, anything else is
// reported. `resumes`: the command is `continue` (going on means resuming; for a step it means reporting).
void Adapter::run(std::function<Stop()> command, const std::string& reason, bool resumes) {
  background([this, command = std::move(command), reason, resumes] { run_here(command, reason, resumes); });
}

void Adapter::run_here(std::function<Stop()> command, const std::string& reason, bool resumes) {
  scopes_.clear();
  for (;;) {
    std::vector<uint64_t> before;
    for (const Breakpoint& b : session().breakpoints()) before.push_back(b.hits);
    Stop stop = command();
    std::vector<int> hit;
    if (stop.reason == Stop::Reason::kBreakpoint) {
      int id = 0;
      if (SourceBreakpoint* b = hit_breakpoint(before, id)) {
        ++b->hits;
        bool stops = b->hit_condition.empty() || hit_condition_holds(b->hit_condition, b->hits);
        if (stops && !b->log_message.empty()) {
          output(interpolate(b->log_message, stop.kernel) + "\n");
          stops = false;
        }
        if (!stops && resumes && !halting_) {
          command = [this] { return session().resume(); };
          continue;
        }
        if (!stops) stop.reason = Stop::Reason::kDone;
      }
      if (id) hit.push_back(id);
    }
    report(stop, reason, hit);
    return;
  }
}

// A log message with each {EXPR} replaced by its value in `kernel` (or the reason it has none).
std::string Adapter::interpolate(const std::string& message, int kernel) {
  std::string out;
  for (size_t i = 0; i < message.size(); ++i) {
    size_t close = message[i] == '{' ? message.find('}', i) : std::string::npos;
    if (close == std::string::npos) {
      out += message[i];
      continue;
    }
    try {
      out += std::to_string(Expression::parse(message.substr(i + 1, close - i - 1), session().symbols()).evaluate(session().context(kernel)));
    } catch (const std::exception& e) {
      out += std::string("<") + e.what() + ">";
    }
    i = close;
  }
  return out;
}

void Adapter::report(const Stop& stop, const std::string& reason, const std::vector<int>& hit) {
  for (const std::string& note : stop.notes) output(note + "\n", stop.reason == Stop::Reason::kStuck ? "stderr" : "console");
  json body{{"threadId", stop.kernel}, {"allThreadsStopped", true}};
  switch (stop.reason) {
    case Stop::Reason::kEnded: {
      std::optional<vm::Fault> fault = session().stepper().fault();
      vm::RunResult r = session().stepper().result();
      output("program ended" + std::string(fault ? " with a fault" : "") + ": " + std::to_string(r.setpoints) + " setpoints\n");
      if (fault) output("fault: " + fault->message() + "\n", "stderr");
      if (!ended_) {
        event("exited", {{"exitCode", fault ? 3 : 0}});
        event("terminated", json::object(), true);
      }
      ended_ = true;
      return;
    }
    case Stop::Reason::kFault: {
      const std::string what = session().machine().kernel(stop.kernel).fault()->message();
      output("kernel " + std::to_string(stop.kernel) + " faulted: " + what + "\n", "stderr");
      body["reason"] = "exception", body["description"] = "fault", body["text"] = what;
      break;
    }
    case Stop::Reason::kBreakpoint:
      body["reason"] = hit.empty() ? reason : "breakpoint";
      if (!hit.empty()) body["hitBreakpointIds"] = hit;
      break;
    case Stop::Reason::kWatch: body["reason"] = "data breakpoint"; break;
    case Stop::Reason::kInterrupted: body["reason"] = "pause"; break;
    case Stop::Reason::kStuck: body["reason"] = "exception", body["text"] = stop.notes.empty() ? "" : stop.notes[0]; break;
    default: body["reason"] = reason == "breakpoint" ? "step" : reason;
  }
  if (!stop.notes.empty()) body["description"] = stop.notes.back();
  if (stop.kernel >= 0 && stop.kernel < session().machine().kernel_count()) session().select_kernel(stop.kernel);
  if (!quiet_) event("stopped", body, true);
}

}  // namespace vepro::debugger::dap
