// The Debug Adapter Protocol requests over one debugging Session: launch, breakpoints, run control, views.
#pragma once

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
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

  // Handles one request (or reports a message that is not one); false once the client has disconnected.
  bool handle(const json& message);
  // An error response naming no request, for a frame the transport could not make a message of.
  void refuse(const std::string& why) { respond(nullptr, false, nullptr, why); }
  // How a pause reaches a running command: the transport's reader counts each pause it reads and raises the
  // flag the session polls; when the transport has handled that pause (in order, after the command it stopped)
  // the flag goes down again, unless a later pause was read meanwhile (that one must stop the command queued
  // before it). Shared with the reader thread.
  struct Interrupt {
    std::atomic<bool> flag{false};
    std::atomic<uint64_t> read{0};
    uint64_t handled = 0;  // the request loop's own
    void pause_read() {
      ++read;  // before the flag, and pause_handled lowers the flag before it reads `read`: whichever way
      flag = true;  // the threads interleave, a pause read after the one handled leaves the flag up
    }
    void pause_handled() {
      flag = false;
      if (read > ++handled) flag = true;
    }
  };
  std::shared_ptr<Interrupt> interrupt() const { return interrupt_; }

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

  void respond(const json& request, bool success, json body, const std::string& message = "");
  void event(const std::string& name, json body = json::object());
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
  void run(std::function<Stop()> command, const std::string& reason, bool resumes);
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
  std::shared_ptr<Interrupt> interrupt_ = std::make_shared<Interrupt>();
  std::optional<Session> session_;
  json launch_arguments_;
  std::vector<std::string> source_dirs_;  // where the line table's relative file names are looked for
  std::map<std::string, std::vector<SourceBreakpoint>> breakpoints_;  // by source path; "" holds the functions
  std::vector<int> watches_;  // the session's watch ids of the data breakpoints
  std::vector<Scope> scopes_;  // variablesReference - 1; cleared when the program moves
  std::function<void()> after_;  // what a request does once its response is sent (run, send stopped)
  bool configured_ = false;
  bool ended_ = false;
  bool disconnected_ = false;
};

}  // namespace vepro::debugger::dap
