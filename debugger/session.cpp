// Run control of a debugging session: the scheduler loop with breakpoints and watches, and undo by replay.
#include "debugger/session.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <stdexcept>

namespace vepro::debugger {

namespace {

using Clock = std::chrono::steady_clock;

void keep_rows(periph::SetpointBlock& s, size_t rows) {
  s.axes.resize(rows * static_cast<size_t>(s.dim));
  s.plc.resize(rows);
  s.event.resize(rows);
  s.flags.resize(rows);
}

}  // namespace

struct Session::Goal {
  std::optional<uint32_t> until;     // stop before the selected kernel executes this code address
  std::function<bool(int k)> done;   // after an instruction of kernel k: has the command done its work?
};

Session::Session(object::Program program, SessionOptions options)
    : program_(std::make_unique<const object::Program>(std::move(program))),
      options_(std::move(options)),
      symbols_(*program_, options_.source_dirs),
      sink_(static_cast<int>(program_->config.dim)),
      checkpoints_(options_.checkpoints),
      tracer_(symbols_) {
  rebuild();
  remember_registers();
  show(kernel_);  // the banner shows kernel 0's first instruction
}

void Session::rebuild() {
  sink_.stream.clear();
  stepper_ = std::make_unique<Stepper>(*program_, sink_, options_.machine);
}

void Session::select_kernel(int k) {
  if (k < 0 || k >= machine().kernel_count())
    throw std::invalid_argument("kernel " + std::to_string(k) + " does not exist: the machine has kernels 0.." +
                                std::to_string(machine().kernel_count() - 1));
  kernel_ = k;
  show(k);  // the user looks at it where it stands
}

void Session::remember_registers() {
  previous_.clear();
  for (int k = 0; k < machine().kernel_count(); ++k) {
    if (!machine().kernel(k).has_registers()) {
      previous_.emplace_back(periph::kRegisterCount, 0);
      continue;
    }
    auto r = machine().kernel(k).registers().r_values(0, periph::kRegisterCount);
    previous_.emplace_back(r.begin(), r.end());
  }
}

Session::Position Session::position(int k) const { return {stepper_->machine().kernel(k).steps(), stepper_->upcoming(k)}; }

void Session::show(int k) {
  shown_.resize(static_cast<size_t>(machine().kernel_count()));
  shown_[static_cast<size_t>(k)] = position(k);
}

bool Session::at_resume_point(int k) const {
  const size_t i = static_cast<size_t>(k);
  return i < shown_.size() && shown_[i] && *shown_[i] == position(k);
}

const Breakpoint* Session::breakpoint_at(int k, size_t pc, std::vector<std::string>& notes) {
  const uint32_t address = machine().code().address(pc);
  for (Breakpoint& b : breakpoints_) {
    if (b.address && *b.address != address) continue;
    if (b.condition) {
      try {
        if (!b.condition->evaluate(context(k))) continue;
      } catch (const std::exception& e) {
        notes.push_back("breakpoint " + std::to_string(b.id) + ": its condition cannot be evaluated in kernel " +
                        std::to_string(k) + ": " + e.what());
      }
    }
    ++b.hits;
    return &b;
  }
  return nullptr;
}

void Session::read_watch(Watch& w) {
  try {
    if (const auto* e = std::get_if<Expression>(&w.target)) {
      w.value = std::to_string(e->evaluate(context(w.kernel)));
      return;
    }
    const CurveName& c = std::get<CurveName>(w.target);
    const periph::RegisterFile& regs = registers_of(machine(), c.kernel.value_or(w.kernel));
    if (c.index >= regs.curve_count()) throw std::invalid_argument("C(" + std::to_string(c.index) + ") is beyond NCR");
    w.value = curve_summary(regs.c(c.index));
    w.print = curve_fingerprint(regs.c(c.index));
  } catch (const std::exception& e) {
    w.value = std::string("(") + e.what() + ")";
  }
}

Stop Session::run(Goal& goal) {
  Stop stop = run_until(goal);
  switch (stop.reason) {
    case Stop::Reason::kBreakpoint:
    case Stop::Reason::kWatch:
    case Stop::Reason::kFault:
    case Stop::Reason::kUntil: kernel_ = stop.kernel; break;
    default: break;
  }
  show(kernel_);
  if (stop.kernel >= 0 && stop.kernel < machine().kernel_count()) show(stop.kernel);
  return stop;
}

Stop Session::run_until(Goal& goal) {
  remember_registers();
  for (;;) {
    if (stepper_->finished()) return Stop{Stop::Reason::kEnded, 0, {}};
    if (interrupt_ && interrupt_->exchange(false)) return Stop{Stop::Reason::kInterrupted, kernel_, {"interrupted"}};
    bool ran = false;
    for (int k : stepper_->order(kernel_)) {
      std::optional<size_t> pc = stepper_->upcoming(k);
      if (!pc) continue;
      if (!at_resume_point(k)) {
        if (goal.until && machine().code().address(*pc) == *goal.until)
          return Stop{Stop::Reason::kUntil, k, {}};
        std::vector<std::string> notes;
        if (const Breakpoint* b = breakpoint_at(k, *pc, notes)) {
          notes.push_back("breakpoint " + std::to_string(b->id) + " (" + b->spec + ") hit by kernel " + std::to_string(k));
          return Stop{Stop::Reason::kBreakpoint, k, notes};
        }
      }
      if (trace_.is_open()) tracer_.before(machine(), k, *pc, sink_.stream.size());
      Clock::time_point started = Clock::now();
      if (!stepper_->try_step(k)) continue;
      history_.push_back(history_entry(k, kernel_));
      checkpoints_.stepped(history_.size(), Clock::now() - started, sink_.stream.size(), *stepper_, history_.bytes());
      ran = true;
      if (trace_.is_open()) {
        std::span<const int32_t> last;
        if (sink_.stream.size()) last = sink_.stream.row(sink_.stream.size() - 1);
        trace_ << tracer_.line(machine(), history_.size(), sink_.stream.size(), last) << '\n';
      }
      if (machine().kernel(k).fault()) return Stop{Stop::Reason::kFault, k, {}};
      Stop watched{Stop::Reason::kWatch, k, {}};
      for (Watch& w : watches_) {
        std::string before = w.value;
        uint64_t print = w.print;
        read_watch(w);
        if (w.value == before && w.print == print) continue;
        watched.notes.push_back("watch " + std::to_string(w.id) + " (" + w.spec + " in kernel " + std::to_string(w.kernel) +
                                "): " + before + " -> " + w.value);
      }
      if (!watched.notes.empty()) return watched;
      if (goal.done && goal.done(k)) return Stop{Stop::Reason::kDone, kernel_, {}};
      break;
    }
    if (!ran) return Stop{Stop::Reason::kStuck, kernel_, {"no kernel can run: kernel " + std::to_string(kernel_) +
                                                            " waits for a kernel that never gets a round"}};
  }
}

Stop Session::step(uint64_t count) {
  uint64_t left = count;
  Goal goal{std::nullopt, [&](int k) { return k == kernel_ && --left == 0; }};
  if (count == 0) return Stop{Stop::Reason::kDone, kernel_, {}};
  return run(goal);
}

Stop Session::next(uint64_t count) {
  if (count == 0) return Stop{Stop::Reason::kDone, kernel_, {}};
  uint64_t left = count;
  size_t depth = machine().kernel(kernel_).call_stack().size();
  Goal goal{std::nullopt, [&](int k) {
              if (k != kernel_) return false;
              size_t now = machine().kernel(k).call_stack().size();
              if (now > depth) return false;  // inside a subroutine the JSR entered
              depth = now;
              return --left == 0;
            }};
  return run(goal);
}

Stop Session::resume(bool step_over) {
  if (!step_over && static_cast<size_t>(kernel_) < shown_.size()) shown_[static_cast<size_t>(kernel_)].reset();
  Goal goal;
  return run(goal);
}

Stop Session::until(uint32_t address) {
  if (!machine().code().index_of(address)) {
    throw std::invalid_argument(hex_address(address) + " is not the address of an instruction");
  }
  Goal goal{address, {}};
  return run(goal);
}

bool Session::has_history(int k) const {
  return history_.any([k](uint8_t e) { return kernel_of(e) == k; });
}

uint64_t Session::backstep(uint64_t count) {
  size_t keep = history_.size();
  uint64_t undone = 0;
  while (undone < count && keep > 0) {
    if (kernel_of(history_[--keep]) != kernel_) continue;
    ++undone;
    while (keep > 0 && kernel_of(history_[keep - 1]) != kernel_ && selected_of(history_[keep - 1]) == kernel_) --keep;
  }
  if (undone == 0 && count > 0)
    throw std::invalid_argument("kernel " + std::to_string(kernel_) + " has executed no instruction: nothing to undo");
  remember_registers();
  const int kernels = machine().kernel_count();
  undo_ = Undo{undone, std::vector<uint64_t>(static_cast<size_t>(kernels), 0), {}, undone < count, false};
  std::vector<uint64_t> steps;  // what each kernel had executed: a faulting instruction is recorded, never run
  std::vector<bool> faulted;
  for (int k = 0; k < kernels; ++k) steps.push_back(machine().kernel(k).steps()), faulted.push_back(machine().kernel(k).fault().has_value());
  replay(keep);
  for (int k = 0; k < kernels; ++k) {
    undo_.by_kernel[static_cast<size_t>(k)] = steps[static_cast<size_t>(k)] - machine().kernel(k).steps();
    if (faulted[static_cast<size_t>(k)] && !machine().kernel(k).fault()) undo_.faults.push_back(k);
  }
  undo_.undone = undo_.by_kernel[static_cast<size_t>(kernel_)];
  show(kernel_);
  for (Watch& w : watches_) read_watch(w);
  if (trace_.is_open()) trace_ << "# backstep: back to instruction " << history_.size() << '\n';
  // Recorded steps: the instructions that ran, and the fault's step whose instruction did not.
  return undo_.undone + static_cast<uint64_t>(std::count(undo_.faults.begin(), undo_.faults.end(), kernel_));
}

// From the nearest checkpoint at or before `keep` (or the start), the recorded schedule up to `keep`.
void Session::replay(size_t keep) {
  checkpoints_.truncate(keep);
  size_t from = 0;  // a checkpoint at n holds the edits made before instruction n, not those made at n
  if (Checkpoints::Entry* c = checkpoints_.nearest(keep)) {
    stepper_->restore(c->snapshot);
    keep_rows(sink_.stream, c->rows);
    from = c->position;
  } else {
    rebuild();
  }
  for (size_t i = from; i < keep; ++i) {
    if (interrupt_ && interrupt_->exchange(false)) {  // the session stays where the replay got to
      undo_.interrupted = true;
      keep = i;
      break;
    }
    replay_edits(i);
    Clock::time_point started = Clock::now();
    if (!stepper_->try_step(kernel_of(history_[i])))
      throw std::logic_error("backstep: the replay diverged from the recorded schedule");
    checkpoints_.stepped(i + 1, Clock::now() - started, sink_.stream.size(), *stepper_, history_.bytes());
  }
  history_.resize(keep);
  std::erase_if(edits_, [keep](const Edit& e) { return e.at > keep; });  // made after the point we are back at
  replay_edits(keep);
}

void Session::restart() {
  remember_registers();
  history_.clear();
  checkpoints_.clear();
  edits_.clear();
  rebuild();
  shown_.clear();
  kernel_ = 0;  // as at the start: kernel 0 and its first instruction are shown
  show(0);
  for (Watch& w : watches_) read_watch(w);
  if (trace_.is_open()) trace_ << "# restart\n";
}

Stop Session::finish() {
  const size_t depth = machine().kernel(kernel_).call_stack().size();
  if (depth == 0 || !stepper_->upcoming(kernel_))
    throw std::invalid_argument("kernel " + std::to_string(kernel_) + " is not in a subroutine");
  Goal goal{std::nullopt, [&](int k) { return k == kernel_ && machine().kernel(k).call_stack().size() < depth; }};
  return run(goal);
}

const Breakpoint& Session::add_breakpoint(std::optional<uint32_t> address, std::optional<Expression> condition,
                                          std::string spec) {
  if (address && !machine().code().index_of(*address))
    throw std::invalid_argument(spec + " is not the address of an instruction");
  breakpoints_.push_back(Breakpoint{next_id_++, address, std::move(condition), std::move(spec), 0});
  return breakpoints_.back();
}

const Watch& Session::add_watch(int kernel, std::variant<Expression, CurveName> target, std::string spec) {
  Watch w{next_id_++, kernel, std::move(target), std::move(spec), "", 0};
  read_watch(w);
  watches_.push_back(std::move(w));
  return watches_.back();
}

bool Session::remove(int id) {
  auto erase = [id](auto& list) { return std::erase_if(list, [id](const auto& item) { return item.id == id; }) > 0; };
  return erase(breakpoints_) || erase(watches_);
}

void Session::remove_all() {
  breakpoints_.clear();
  watches_.clear();
}

void Session::trace_on(const std::string& path) {
  trace_off();
  trace_.open(path, std::ios::trunc);
  if (!trace_) throw std::invalid_argument("cannot write the trace file " + path);
  trace_path_ = path;
}

void Session::trace_off() {
  if (trace_.is_open()) trace_.close();
  trace_path_.clear();
}

}  // namespace vepro::debugger
