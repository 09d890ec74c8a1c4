// The Debug Adapter Protocol requests over one debugging Session: launch, breakpoints, run control, views.
#pragma once

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "debugger/session.h"

namespace vepro::debugger::dap {

using nlohmann::json;

// A request's mistake (bad arguments, nothing launched): an error response with this message.
class RequestError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Adapter {
 public:
  // `send` gets every response and event, without "seq" (the transport numbers them).
  using Send = std::function<void(json message)>;
  explicit Adapter(Send send) : send_(std::move(send)) {}
  ~Adapter() { halt(); }
  Adapter(const Adapter&) = delete;
  Adapter& operator=(const Adapter&) = delete;

  // Handles one request (or reports a message that is not one); false once the client has disconnected. A run
  // command (continue, the steps, stepBack, reverseContinue, a REPL command) runs on a worker thread, so that
  // this returns at once: while it runs, threads, stackTrace (a running frame), pause, terminate, disconnect and
  // restart are answered, every other request is refused as needing a stopped program.
  bool handle(const json& message);
  // An error response naming no request, for a frame the transport could not make a message of.
  void refuse(const std::string& why) { respond(nullptr, false, nullptr, why); }
  // Stops a running command without a stopped event and waits for its thread (the client has gone).
  void halt();
  // Whether a command runs on the worker thread.
  bool running();

 private:
  // Log points and hit counts live here: the session only knows "stop at this address if".
  struct SourceBreakpoint {
    int id = 0;  // the session's breakpoint id
    std::string hit_condition;
    std::string log_message;
    uint64_t hits = 0;
    bool function = false;
  };
  // What a variablesReference lists.
  struct Scope {
    enum class Kind { kRegisters, kFlags, kCurves, kCurve, kAxis, kPlc, kSetpoints };
    Kind kind;
    int kernel = 0;
    int curve = 0;
    int axis = 0;
  };

  using Handler = std::function<json(Adapter&, const json& arguments)>;
  static const std::map<std::string, Handler>& handlers();

  // Every message goes out through send(); `last`: the worker's final message of a command (a stopped or
  // terminated event, or a REPL command's response): the program counts as stopped before the client sees it.
  void send(json message, bool last = false);
  void respond(const json& request, bool success, json body, const std::string& message = "", bool last = false);
  void event(const std::string& name, json body = json::object(), bool last = false);
  // Runs `job` on the worker thread (after the response is sent); its end marks the program stopped.
  void background(std::function<void()> job);
  // Interrupts a running command and waits for its thread; `quiet`: it sends no stopped event.
  void stop_running(bool quiet);
  json running_frame(int k) const;
  void output(const std::string& text, const std::string& category = "console");
  Session& session();
  int kernel_of_thread(const json& arguments);
  int kernel_of_frame(const json& arguments);

  // adapter.cpp: life cycle, breakpoints, threads, the stack, evaluate, disassemble, memory.
  json initialize(const json& a);
  json launch(const json& a);
  json configuration_done(const json& a);
  json set_breakpoints(const json& a);
  json set_function_breakpoints(const json& a);
  json threads(const json& a);
  json stack_trace(const json& a);
  json evaluate(const json& a);
  json disassemble(const json& a);
  json read_memory(const json& a);
  json restart(const json& a);
  json terminate(const json& a);
  json disconnect(const json& a);
  json source_of(uint32_t address) const;
  std::string source_path(const std::string& stored) const;

  // run.cpp: run control and what a stop tells the client.
  json resume(const json& a);
  json next(const json& a);
  json step_in(const json& a);
  json step_out(const json& a);
  json step_back(const json& a);
  json reverse_continue(const json& a);
  json pause(const json& a);
  void run(std::function<Stop()> command, const std::string& reason, bool resumes);  // on the worker
  void run_here(std::function<Stop()> command, const std::string& reason, bool resumes);
  void report(const Stop& stop, const std::string& reason, const std::vector<int>& hit);
  SourceBreakpoint* hit_breakpoint(const std::vector<uint64_t>& hits_before, int& session_id);
  std::string interpolate(const std::string& message, int kernel);
  std::pair<uint32_t, uint32_t> line_of(int kernel);
  Stop by_line(const std::function<Stop()>& one);
  void start();  // after configurationDone or restart: stop on entry or run

  // variables.cpp: scopes, variables, setVariable and data breakpoints (the session's watches).
  json scopes(const json& a);
  json variables(const json& a);
  json set_variable(const json& a);
  json data_breakpoint_info(const json& a);
  json set_data_breakpoints(const json& a);
  int reference(Scope scope);

  Send send_;
  std::mutex mutex_;                // the output, and running_ with it
  bool running_ = false;            // a command runs on worker_
  std::thread worker_;
  std::atomic<bool> interrupt_{false};  // the session polls it before every instruction
  std::atomic<bool> halting_{false};    // a command of several runs (a line step, a log point's resume) stops too
  std::atomic<bool> quiet_{false};      // the interrupted command sends no stopped event (terminate, restart)
  json threads_ = json::array();       // the kernels with a block, fixed at launch: answered while running
  int kernel_count_ = 0;
  std::optional<Session> session_;
  json launch_arguments_;
  std::vector<std::string> source_dirs_;  // where the line table's relative file names are looked for
  std::map<std::string, std::vector<SourceBreakpoint>> breakpoints_;  // by source path; "" holds the functions
  std::vector<int> watches_;  // the session's watch ids of the data breakpoints
  std::vector<Scope> scopes_;  // variablesReference - 1; cleared when the program moves
  std::function<void()> after_;  // what a request does once its response is sent (run, send stopped)
  bool deferred_ = false;        // the handler's request is answered later (a REPL command, by the worker)
  json request_;                 // the request being handled
  bool configured_ = false;
  bool ended_ = false;
  bool disconnected_ = false;
};

}  // namespace vepro::debugger::dap
