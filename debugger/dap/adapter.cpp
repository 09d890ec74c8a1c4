// Dispatch of DAP requests, and the requests about the program: launch, breakpoints, threads, stack, code, memory.
#include "debugger/dap/adapter.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>

#include "assembler/assembler.h"
#include "debugger/commands.h"
#include "debugger/dap/arguments.h"
#include "object/vbin.h"

namespace vepro::debugger::dap {

const std::map<std::string, Adapter::Handler>& Adapter::handlers() {
  static const std::map<std::string, Handler> table{
      {"initialize", &Adapter::initialize},
      {"launch", &Adapter::launch},
      {"configurationDone", &Adapter::configuration_done},
      {"setBreakpoints", &Adapter::set_breakpoints},
      {"setFunctionBreakpoints", &Adapter::set_function_breakpoints},
      {"setExceptionBreakpoints", [](Adapter&, const json&) { return json::object(); }},
      {"dataBreakpointInfo", &Adapter::data_breakpoint_info},
      {"setDataBreakpoints", &Adapter::set_data_breakpoints},
      {"threads", &Adapter::threads},
      {"stackTrace", &Adapter::stack_trace},
      {"scopes", &Adapter::scopes},
      {"variables", &Adapter::variables},
      {"setVariable", &Adapter::set_variable},
      {"evaluate", &Adapter::evaluate},
      {"continue", &Adapter::resume},
      {"next", &Adapter::next},
      {"stepIn", &Adapter::step_in},
      {"stepOut", &Adapter::step_out},
      {"stepBack", &Adapter::step_back},
      {"reverseContinue", &Adapter::reverse_continue},
      {"pause", &Adapter::pause},
      {"disassemble", &Adapter::disassemble},
      {"readMemory", &Adapter::read_memory},
      {"restart", &Adapter::restart},
      {"terminate", &Adapter::terminate},
      {"disconnect", &Adapter::disconnect},
  };
  return table;
}

namespace {

// The arguments the DAP specification requires of a request, each with its JSON type; a request missing one,
// or holding it with another type, is refused (never answered as if 0 or "" had been sent).
enum class Type { kInteger, kString, kArray, kObject };
struct Required {
  const char* key;
  Type type;
};
const std::map<std::string, std::vector<Required>>& required_arguments() {
  static const std::map<std::string, std::vector<Required>> table{
      {"initialize", {{"adapterID", Type::kString}}},
      {"launch", {}},  // the arguments object itself ("program" is checked by launch)
      {"setBreakpoints", {{"source", Type::kObject}}},
      {"setFunctionBreakpoints", {{"breakpoints", Type::kArray}}},
      {"setExceptionBreakpoints", {{"filters", Type::kArray}}},
      {"dataBreakpointInfo", {{"name", Type::kString}}},
      {"setDataBreakpoints", {{"breakpoints", Type::kArray}}},
      {"stackTrace", {{"threadId", Type::kInteger}}},
      {"scopes", {{"frameId", Type::kInteger}}},
      {"variables", {{"variablesReference", Type::kInteger}}},
      {"setVariable", {{"variablesReference", Type::kInteger}, {"name", Type::kString}, {"value", Type::kString}}},
      {"evaluate", {{"expression", Type::kString}}},
      {"continue", {{"threadId", Type::kInteger}}},
      {"next", {{"threadId", Type::kInteger}}},
      {"stepIn", {{"threadId", Type::kInteger}}},
      {"stepOut", {{"threadId", Type::kInteger}}},
      {"stepBack", {{"threadId", Type::kInteger}}},
      {"reverseContinue", {{"threadId", Type::kInteger}}},
      {"pause", {{"threadId", Type::kInteger}}},
      {"disassemble", {{"memoryReference", Type::kString}, {"instructionCount", Type::kInteger}}},
      {"readMemory", {{"memoryReference", Type::kString}, {"count", Type::kInteger}}},
  };
  return table;
}

// Why the request's arguments do not do, or "" when they do.
std::string argument_mistake(const std::string& command, const json* arguments) {
  if (arguments && !arguments->is_object()) return "\"arguments\" must be an object";
  auto it = required_arguments().find(command);
  if (it == required_arguments().end()) return "";
  if (!arguments) return command + " needs arguments";
  for (const Required& r : it->second) {
    const json* v = member(*arguments, r.key);
    if (!v) return command + " needs \"" + r.key + "\"";
    const bool right = r.type == Type::kInteger ? v->is_number_integer()
                       : r.type == Type::kString ? v->is_string()
                       : r.type == Type::kArray  ? v->is_array()
                                                 : v->is_object();
    static const char* const kinds[] = {"an integer", "a string", "an array", "an object"};
    if (!right) return "\"" + std::string(r.key) + "\" must be " + kinds[static_cast<int>(r.type)];
  }
  return "";
}

}  // namespace

bool Adapter::handle(const json& message) {
  const json* command = message.is_object() ? member(message, "command") : nullptr;
  if (!message.is_object() || !member(message, "type") || message.at("type") != "request" || !command || !command->is_string()) {
    respond(message, false, nullptr, "not a DAP request (an object with \"type\": \"request\" and a \"command\")");
    return true;
  }
  auto it = handlers().find(command->get<std::string>());
  if (it == handlers().end()) {
    respond(message, false, nullptr, "unknown command '" + command->get<std::string>().substr(0, 80) + "'");
    return true;
  }
  const json* arguments = member(message, "arguments");
  if (std::string why = argument_mistake(it->first, arguments); !why.empty()) {
    respond(message, false, nullptr, why);
    return true;
  }
  static const std::set<std::string> while_running{"initialize", "threads", "stackTrace", "pause", "terminate", "disconnect", "restart"};
  if (running() && !while_running.contains(it->first)) {
    respond(message, false, nullptr,
            it->first == "evaluate" ? "the program is running: pause it to evaluate an expression or run a command"
                                    : "the program is running: pause it first (" + it->first + " needs a stopped program)");
    return true;
  }
  after_ = nullptr;
  deferred_ = false;
  request_ = message;
  try {
    json body = std::invoke(it->second, *this, arguments ? *arguments : json::object());
    if (!deferred_) respond(message, true, std::move(body));
  } catch (const std::exception& e) {  // RequestError, a session's invalid_argument, a json type_error, a FaultError
    after_ = nullptr;
    respond(message, false, nullptr, e.what());
  }
  if (std::function<void()> then = std::exchange(after_, nullptr)) {
    try {
      then();
    } catch (const std::exception& e) {
      output(std::string("error: ") + e.what() + "\n", "stderr");
    }
  }
  return !disconnected_;
}

bool Adapter::running() {
  std::lock_guard lock(mutex_);
  return running_;
}

void Adapter::send(json message, bool last) {
  std::lock_guard lock(mutex_);
  if (last) {  // before the client can see it and ask about the stopped program
    running_ = false;
    interrupt_ = false;
  }
  send_(std::move(message));
}

void Adapter::background(std::function<void()> job) {
  if (worker_.joinable()) worker_.join();  // a command that has sent its last message, or ended
  interrupt_ = false;
  halting_ = false;
  quiet_ = false;
  {
    std::lock_guard lock(mutex_);
    running_ = true;
  }
  worker_ = std::thread([this, job = std::move(job)] {
    try {
      job();
    } catch (const std::exception& e) {
      output(std::string("error: ") + e.what() + "\n", "stderr");
    }
    std::lock_guard lock(mutex_);  // a command that sent no last message (a run after the end, an error)
    running_ = false;
    interrupt_ = false;
  });
}

void Adapter::stop_running(bool quiet) {
  if (!worker_.joinable()) return;
  {
    std::lock_guard lock(mutex_);
    if (running_) {
      quiet_ = quiet;
      halting_ = true;
      interrupt_ = true;
    }
  }
  worker_.join();
  quiet_ = false;
}

void Adapter::halt() { stop_running(true); }

void Adapter::respond(const json& request, bool success, json body, const std::string& message, bool last) {
  json r{{"type", "response"}, {"success", success}, {"request_seq", 0}, {"command", ""}};
  if (request.is_object()) {
    if (const json* seq = member(request, "seq"); seq && seq->is_number_integer()) r["request_seq"] = *seq;
    if (const json* c = member(request, "command"); c && c->is_string()) r["command"] = *c;
  }
  if (!message.empty()) {
    r["message"] = message;
    if (!success) r["body"] = {{"error", {{"id", 1}, {"format", message}, {"showUser", true}}}};
  }
  if (success && !body.is_null()) r["body"] = std::move(body);
  send(std::move(r), last);
}

void Adapter::event(const std::string& name, json body, bool last) {
  send(json{{"type", "event"}, {"event", name}, {"body", std::move(body)}}, last);
}

void Adapter::output(const std::string& text, const std::string& category) {
  event("output", {{"category", category}, {"output", text}});
}

Session& Adapter::session() {
  if (!session_) throw RequestError("no program: launch one first");
  return *session_;
}

int Adapter::kernel_of_thread(const json& a) {
  int k = integer(a, "threadId", session().kernel());
  session().select_kernel(k);
  return k;
}

// Frame ids are kernel * 1000 + depth (the call stack holds at most 256 frames).
int Adapter::kernel_of_frame(const json& a) {
  if (!member(a, "frameId")) return session().kernel();
  int k = integer(a, "frameId", 0) / 1000;
  if (k < 0 || k >= session().machine().kernel_count()) throw RequestError("no frame " + std::to_string(integer(a, "frameId", 0)));
  return k;
}

json Adapter::initialize(const json&) {
  return {{"supportsConfigurationDoneRequest", true},
          {"supportsStepBack", true},
          {"supportsConditionalBreakpoints", true},
          {"supportsHitConditionalBreakpoints", true},
          {"supportsLogPoints", true},
          {"supportsFunctionBreakpoints", true},
          {"supportsDataBreakpoints", true},
          {"supportsSetVariable", true},
          {"supportsEvaluateForHovers", true},
          {"supportsDisassembleRequest", true},
          {"supportsReadMemoryRequest", true},
          {"supportsRestartRequest", true},
          {"supportsTerminateRequest", true},
          {"supportsInstructionBreakpoints", false}};
}

json Adapter::launch(const json& a) {
  if (session_) throw RequestError("a program is already launched");
  const std::string path = string(a, "program", "");
  if (path.empty()) throw RequestError("launch needs \"program\": a .vasm source or a .vbin object file");
  std::vector<std::string> include = strings(a, "include");
  // Every argument is checked before the program is read: a wrong one is refused without the assembler's output.
  SessionOptions options;
  options.machine.kernels = integer(a, "kernels", 1 + static_cast<int>(isa::kMaxKernel));
  if (options.machine.kernels < 1 || options.machine.kernels > 16) throw RequestError("\"kernels\" must be 1..16");
  const int64_t max_steps = integer64(a, "maxSteps", 1'000'000'000);
  if (max_steps < 0) throw RequestError("\"maxSteps\" must be 0 (no limit) or more");
  options.machine.max_steps = static_cast<uint64_t>(max_steps);
  // safeZ: a register number, or a string (a DEF name, R(i) or a number) resolved once the program is read.
  std::string safe_z;
  if (const json* z = member(a, "safeZ"); z && z->is_number_integer()) safe_z = std::to_string(z->get<int64_t>());
  else safe_z = string(a, "safeZ", "");  // refuses any other type: "must be a string"
  options.source_dirs = strings(a, "sourceDirs");
  boolean(a, "stopOnEntry", false);
  std::optional<std::string> bytes = assembler::read_whole_file(path);
  if (!bytes) throw RequestError(path + ": cannot read the program");
  std::optional<object::Program> program;
  if (path.ends_with(".vasm")) {
    assembler::Options assembly;
    assembly.include_dirs = include;
    assembler::Result r = assembler::assemble(*bytes, std::filesystem::absolute(path).lexically_normal().string(), assembly);
    std::string diagnostics;
    for (const assembler::Diagnostic& d : r.diagnostics) diagnostics += assembler::format(d) + "\n";
    if (!r.ok()) throw RequestError(path + " does not assemble:\n" + diagnostics);
    if (!diagnostics.empty()) output(diagnostics, "stderr");
    program = std::move(*r.program);
  } else {
    auto read = object::read(std::as_bytes(std::span(bytes->data(), bytes->size())));
    if (!read) throw RequestError(path + ": " + read.error().message());
    program = std::move(*read);
  }
  if (!safe_z.empty()) {
    unsigned r = 0;
    try {
      r = Symbols(*program, {}).register_index(safe_z);
    } catch (const std::invalid_argument& e) {
      throw RequestError(std::string("safeZ: ") + e.what());
    }
    if (r < 1 || r >= static_cast<unsigned>(periph::kStatusRegister)) throw RequestError("safeZ " + safe_z + " is outside R(1)..R(1022)");
    options.machine.safe_z_register = r;
  }
  options.source_dirs.push_back(std::filesystem::absolute(path).parent_path().string());
  options.source_dirs.insert(options.source_dirs.end(), include.begin(), include.end());
  source_dirs_ = options.source_dirs;
  session_.emplace(std::move(*program), options);
  session_->set_interrupt(&interrupt_);
  kernel_count_ = session_->machine().kernel_count();
  for (int k = 0; k < kernel_count_; ++k)
    if (k == 0 || session_->machine().code().block(k)) threads_.push_back({{"id", k}, {"name", "kernel " + std::to_string(k)}});
  launch_arguments_ = a;
  after_ = [this] { event("initialized"); };  // now breakpoints can be checked against the program's line table
  return json::object();
}

json Adapter::configuration_done(const json&) {
  session();
  if (configured_) return json::object();
  configured_ = true;
  after_ = [this] { start(); };
  return json::object();
}

void Adapter::start() {
  if (boolean(launch_arguments_, "stopOnEntry", false)) {
    event("stopped", {{"reason", "entry"}, {"threadId", 0}, {"allThreadsStopped", true}});
    return;
  }
  // Nothing has been shown: a breakpoint on kernel 0's first instruction stops it.
  run([this] { return session().resume(false); }, "breakpoint", true);
}

// A line table file name as the client names sources: an absolute path (as found in the source folders).
std::string Adapter::source_path(const std::string& stored) const {
  namespace fs = std::filesystem;
  if (fs::path(stored).is_absolute()) return stored;
  std::error_code ec;
  for (const std::string& dir : source_dirs_)
    if (fs::exists(fs::path(dir) / stored, ec)) return fs::absolute(fs::path(dir) / stored).lexically_normal().string();
  return fs::absolute(fs::path(source_dirs_.back()) / stored).lexically_normal().string();
}

json Adapter::source_of(uint32_t address) const {
  const object::LineEntry* e = session_->symbols().line_of(address);
  if (!e) return nullptr;
  std::string path = source_path(session_->program().files[e->file]);
  return {{"name", std::filesystem::path(path).filename().string()}, {"path", path}};
}

json Adapter::set_breakpoints(const json& a) {
  const json& source = member_object(a, "source");
  const std::string path = string(source, "path", "");
  if (path.empty()) throw RequestError("setBreakpoints needs source.path");
  const json& list = member_array(a, "breakpoints");
  for (size_t i = 0; i < list.size(); ++i) needs(list[i], "breakpoints", i, "line"), integer(list[i], "line", 0);  // before any is changed
  for (const SourceBreakpoint& b : breakpoints_[path]) session().remove(b.id);
  breakpoints_[path].clear();
  json result = json::array();
  // The line table's name of the file at `path`.
  std::string file, missing = "no code from " + path + " in this program";
  const std::string wanted = std::filesystem::absolute(path).lexically_normal().string();
  for (const std::string& f : session().program().files)
    if (source_path(f) == wanted) file = f, missing.clear();
  for (const json& b : list) {
    const int line = integer(b, "line", 0);
    if (!missing.empty() || line <= 0) {
      result.push_back({{"verified", false}, {"line", line}, {"message", missing.empty() ? "no line" : missing}});
      continue;
    }
    try {
      uint32_t address = session().symbols().address_of_line(file, static_cast<uint32_t>(line));
      std::optional<Expression> condition;
      if (std::string c = string(b, "condition", ""); !c.empty()) condition = Expression::parse(c, session().symbols());
      const Breakpoint& added = session().add_breakpoint(address, std::move(condition),
                                                         std::filesystem::path(path).filename().string() + ":" + std::to_string(line));
      breakpoints_[path].push_back({added.id, string(b, "hitCondition", ""), string(b, "logMessage", ""), 0, false});
      const object::LineEntry* e = session().symbols().line_of(address);
      result.push_back({{"id", added.id}, {"verified", true}, {"line", e ? e->line : line}, {"source", source_of(address)},
                        {"instructionReference", hex(address)}});
    } catch (const std::invalid_argument& e) {
      result.push_back({{"verified", false}, {"line", line}, {"message", e.what()}});
    }
  }
  return {{"breakpoints", result}};
}

json Adapter::set_function_breakpoints(const json& a) {
  const json& list = member_array(a, "breakpoints");
  for (size_t i = 0; i < list.size(); ++i) needs(list[i], "breakpoints", i, "name"), string(list[i], "name", "");  // before any is changed
  for (const SourceBreakpoint& b : breakpoints_[""]) session().remove(b.id);
  breakpoints_[""].clear();
  json result = json::array();
  for (const json& b : list) {
    const std::string name = string(b, "name", "");
    const object::Symbol* s = session().symbols().find(name);
    if (!s || s->kind != object::SymbolKind::label) {
      result.push_back({{"verified", false}, {"message", "no label '" + name + "'" + session().symbols().suggestion(name)}});
      continue;
    }
    std::optional<Expression> condition;
    if (std::string c = string(b, "condition", ""); !c.empty()) condition = Expression::parse(c, session().symbols());
    const Breakpoint& added = session().add_breakpoint(s->value, std::move(condition), name);
    breakpoints_[""].push_back({added.id, string(b, "hitCondition", ""), "", 0, true});
    json r{{"id", added.id}, {"verified", true}, {"instructionReference", hex(s->value)}};
    if (json src = source_of(s->value); !src.is_null()) r["source"] = src, r["line"] = session().symbols().line_of(s->value)->line;
    result.push_back(r);
  }
  return {{"breakpoints", result}};
}

json Adapter::threads(const json&) { return {{"threads", threads_}}; }

// While a command runs, a kernel's stack is one frame that says so (the machine changes under it).
json Adapter::running_frame(int k) const {
  json frame{{"id", k * 1000}, {"name", "kernel " + std::to_string(k) + " (running)"}, {"line", 0}, {"column", 0},
             {"presentationHint", "label"}};
  return {{"stackFrames", json::array({frame})}, {"totalFrames", 1}};
}

json Adapter::stack_trace(const json& a) {
  if (!session_) throw RequestError("no program: launch one first");
  const json* thread = member(a, "threadId");
  if (!thread) throw RequestError("stackTrace needs \"threadId\"");
  const int k = integer(a, "threadId", 0);
  if (k < 0 || k >= kernel_count_) throw RequestError("no thread " + std::to_string(k));
  integer(a, "startFrame", 0), integer(a, "levels", 0);  // wrong types are refused while running too
  if (running()) return running_frame(k);
  std::vector<Frame> frames = session().call_stack(k);
  const size_t first = static_cast<size_t>(std::max(0, integer(a, "startFrame", 0)));
  const int levels = integer(a, "levels", 0);
  json list = json::array();
  for (size_t i = first; i < frames.size() && (levels <= 0 || list.size() < static_cast<size_t>(levels)); ++i) {
    const Frame& f = frames[i];
    json frame{{"id", k * 1000 + static_cast<int>(i)}, {"name", f.label.empty() ? hex(f.address) : f.label},
               {"line", 0}, {"column", 0}, {"instructionPointerReference", hex(f.address)}};
    if (json src = source_of(f.address); !src.is_null()) {
      frame["source"] = src;
      frame["line"] = session().symbols().line_of(f.address)->line;
      frame["column"] = 1;
    }
    list.push_back(frame);
  }
  return {{"stackFrames", list}, {"totalFrames", frames.size()}};
}

// watch and hover: an expression; repl: an expression, or else a `vepro debug` command (its output is the result).
json Adapter::evaluate(const json& a) {
  const std::string text = string(a, "expression", "");
  const int k = kernel_of_frame(a);
  try {
    int64_t v = Expression::parse(text, session().symbols()).evaluate(session().context(k));
    return {{"result", std::to_string(v)}, {"variablesReference", 0}};
  } catch (const std::invalid_argument&) {
    if (string(a, "context", "") != "repl") throw;
  }
  // A command may run the program: on the worker thread, so that pause and Stop reach it; it answers itself.
  deferred_ = true;
  after_ = [this, text, request = request_] {
    background([this, text, request] {
      const uint64_t before = session().executed();
      Debugger debugger(session());
      std::ostringstream out;
      const size_t errors = debugger.errors();
      debugger.execute(text, out);
      const bool failed = debugger.errors() != errors;
      const bool moved = session().executed() != before;
      if (moved) scopes_.clear();
      if (failed) respond(request, false, nullptr, out.str().empty() ? "the command failed" : out.str(), !moved);
      else respond(request, true, {{"result", out.str()}, {"variablesReference", 0}}, "", !moved);
      if (moved) event("stopped", {{"reason", "step"}, {"threadId", session().kernel()}, {"allThreadsStopped", true}}, true);
    });
  };
  return nullptr;
}

json Adapter::disassemble(const json& a) {
  const vm::Code& code = session().machine().code();
  const int64_t base = address(a, "memoryReference") + integer(a, "offset", 0);
  const int count = integer(a, "instructionCount", 0);
  if (count < 0 || count > 100000) throw RequestError("instructionCount must be 0..100000");
  size_t index = 0;  // the first instruction at or after the address
  while (index < code.size() && code.address(index) < base) ++index;
  int64_t i = static_cast<int64_t>(index) + integer(a, "instructionOffset", 0);
  json list = json::array();
  for (int n = 0; n < count; ++n, ++i) {
    if (i < 0 || i >= static_cast<int64_t>(code.size())) {
      list.push_back({{"address", hex(static_cast<uint32_t>(i < 0 ? 0 : code.address(code.size())))}, {"instruction", "(no code)"},
                      {"presentationHint", "invalid"}});
      continue;
    }
    uint32_t at = code.address(static_cast<size_t>(i));
    json entry{{"address", hex(at)}, {"instruction", code.text(static_cast<size_t>(i))}};
    if (std::string label = session().symbols().label_of(at); !label.empty()) entry["symbol"] = label;
    if (json src = source_of(at); !src.is_null()) entry["location"] = src, entry["line"] = session().symbols().line_of(at)->line;
    list.push_back(entry);
  }
  return {{"instructions", list}};
}

json Adapter::read_memory(const json& a) {
  const int64_t start = address(a, "memoryReference") + integer(a, "offset", 0);
  if (start < 0 || start > UINT32_MAX) throw RequestError("the address " + std::to_string(start) + " is outside 32 bits");
  const int count = integer(a, "count", 0);
  if (count < 0 || count > (1 << 20)) throw RequestError("count must be 0..1048576 bytes");
  std::string bytes;
  const periph::MemoryImage& memory = session().machine().mmu().memory();
  const object::Program& program = session().program();
  for (int64_t at = start; at < start + count; ++at) {
    const int64_t word_at = at - at % 4;  // at >= 0
    uint32_t word = 0;
    if (word_at >= program.code_origin && word_at < static_cast<int64_t>(program.code_end())) {
      word = program.code[static_cast<size_t>(word_at - program.code_origin) / 4];  // the code section, as `x` shows it
    } else {
      try {
        word = memory.word(word_at);
      } catch (const periph::FaultError&) {
        break;
      }
    }
    bytes.push_back(static_cast<char>(word >> (8 * (at % 4)) & 0xff));  // little-endian words
  }
  return {{"address", hex(static_cast<uint32_t>(start))}, {"data", base64(bytes)},
          {"unreadableBytes", count - static_cast<int>(bytes.size())}};
}

json Adapter::restart(const json&) {
  session();
  stop_running(true);
  session().restart();
  for (auto& [path, list] : breakpoints_)
    for (SourceBreakpoint& b : list) b.hits = 0;
  scopes_.clear();
  ended_ = false;
  after_ = [this] { start(); };
  return json::object();
}

json Adapter::terminate(const json&) {
  session();
  stop_running(true);
  after_ = [this] {
    if (!ended_) event("terminated");
    ended_ = true;
  };
  return json::object();
}

json Adapter::disconnect(const json&) {
  stop_running(true);
  disconnected_ = true;
  return json::object();
}

}  // namespace vepro::debugger::dap
