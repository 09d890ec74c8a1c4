// A DAP client for the tests: vepro dap's serve() on a thread behind two pipes, requests written one at a time,
// every message read by a reader thread and kept in order, each wait bounded (a missing answer fails, never hangs).
#pragma once

#include <ext/stdio_filebuf.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "debugger/dap/framing.h"
#include "debugger/dap/server.h"

#ifndef VEPRO_DAP_PATIENCE
#define VEPRO_DAP_PATIENCE 60
#endif

namespace vepro::debugger::testing {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

// Generous: a wait that long means the answer never comes (a loaded machine, a sanitizer, still far inside).
inline constexpr std::chrono::seconds kPatience{VEPRO_DAP_PATIENCE};

class DapClient {
 public:
  DapClient() {
    if (pipe(to_server_) != 0 || pipe(from_server_) != 0) throw std::runtime_error("pipe");
    server_ = std::thread([this] {
      __gnu_cxx::stdio_filebuf<char> in_buf(to_server_[0], std::ios::in), out_buf(from_server_[1], std::ios::out);
      std::istream in(&in_buf);
      std::ostream out(&out_buf);
      status_ = dap::serve(in, out, log_);
    });  // the buffers close the server's ends of the pipes, so the reader below sees the end
    reader_ = std::thread([this] {
      __gnu_cxx::stdio_filebuf<char> buf(from_server_[0], std::ios::in);
      std::istream answers(&buf);
      try {
        while (std::optional<std::string> body = dap::read_frame(answers)) {
          std::lock_guard lock(mutex_);
          messages_.push_back(json::parse(*body));
          arrived_.push_back(Clock::now());
          ready_.notify_all();
        }
      } catch (const std::exception& e) {
        ADD_FAILURE() << "the client could not read the server: " << e.what();
      }
      std::lock_guard lock(mutex_);
      closed_ = true;
      ready_.notify_all();
    });
  }
  ~DapClient() { finish(); }

  // Sends a request; its seq.
  int send(const std::string& command, json arguments = nullptr) {
    json r{{"seq", ++seq_}, {"type", "request"}, {"command", command}};
    if (!arguments.is_null()) r["arguments"] = std::move(arguments);
    const std::string body = r.dump();
    const std::string bytes = "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
    sent_ = Clock::now();
    if (write(to_server_[1], bytes.data(), bytes.size()) != static_cast<ssize_t>(bytes.size())) ADD_FAILURE() << "write";
    return seq_;
  }
  // The first message from `from` on that satisfies `match` (its index in messages()); fails after kPatience.
  size_t await(const std::function<bool(const json&)>& match, size_t from = 0) {
    std::unique_lock lock(mutex_);
    size_t i = from;
    const bool found = ready_.wait_for(lock, kPatience, [&] {
      for (; i < messages_.size(); ++i)
        if (match(messages_[i])) return true;
      return closed_;
    });
    if (!found || i >= messages_.size()) {
      std::string last;  // what did come, to tell why
      for (size_t j = messages_.size() > 6 ? messages_.size() - 6 : 0; j < messages_.size(); ++j) last += "\n  " + messages_[j].dump().substr(0, 300);
      throw std::runtime_error("no such message came: the server " + std::string(closed_ ? "closed" : "went quiet") + "; the last ones:" + last);
    }
    return i;
  }
  // Sends a request and waits for its response.
  json request(const std::string& command, json arguments = nullptr) {
    const int seq = send(command, std::move(arguments));
    return message(await([seq](const json& m) { return m["type"] == "response" && m["request_seq"] == seq; }));
  }
  // The next `name` event after message `from` (by default: after every message seen so far).
  json event(const std::string& name, size_t from = SIZE_MAX) {
    if (from == SIZE_MAX) from = seen();
    return message(await([&name](const json& m) { return m["type"] == "event" && m["event"] == name; }, from));
  }
  // How long after the last send() message i arrived.
  std::chrono::milliseconds latency(size_t i) {
    std::lock_guard lock(mutex_);
    return std::chrono::duration_cast<std::chrono::milliseconds>(arrived_.at(i) - sent_);
  }
  size_t seen() {
    std::lock_guard lock(mutex_);
    return messages_.size();
  }
  json message(size_t i) {
    std::lock_guard lock(mutex_);
    return messages_.at(i);
  }
  std::vector<json> messages() {
    std::lock_guard lock(mutex_);
    return {messages_.begin(), messages_.end()};
  }
  std::vector<json> events(const std::string& name) {
    std::vector<json> out;
    for (const json& m : messages())
      if (m["type"] == "event" && m["event"] == name) out.push_back(m);
    return out;
  }
  // A reference that stays valid: the deque only grows at its end.
  const json& response(const std::string& command) {
    std::lock_guard lock(mutex_);
    for (const json& m : messages_)
      if (m["type"] == "response" && m["command"] == command) return m;
    throw std::runtime_error("no response to " + command);
  }
  // Ends the input (the client goes away) and waits for the server: its exit status.
  int finish() {
    if (to_server_[1] >= 0) close(to_server_[1]), to_server_[1] = -1;
    if (server_.joinable()) server_.join();
    if (reader_.joinable()) reader_.join();
    return status_;
  }
  std::string log() const { return log_.str(); }

 private:
  int to_server_[2]{-1, -1}, from_server_[2]{-1, -1};
  std::thread server_, reader_;
  int status_ = -1;
  std::ostringstream log_;
  int seq_ = 0;
  Clock::time_point sent_;
  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<json> messages_;
  std::deque<Clock::time_point> arrived_;
  bool closed_ = false;
};

// Is m a stopped or a terminated event (how a run command ends)?
inline bool run_ended(const json& m) { return m["type"] == "event" && (m["event"] == "stopped" || m["event"] == "terminated"); }

// The requests in order, each answer awaited; after a run command that succeeded, its stopped or terminated event.
inline void converse(DapClient& client, const std::vector<json>& list) {
  static const std::set<std::string> runs{"configurationDone", "continue", "next", "stepIn", "stepOut", "stepBack", "reverseContinue", "restart"};
  for (const json& r : list) {
    const size_t before = client.seen();
    json response = client.request(r["command"], r.contains("arguments") ? r["arguments"] : json(nullptr));
    if (response["success"] && runs.contains(r["command"].get<std::string>())) client.await(run_ended, before);
  }
}

}  // namespace vepro::debugger::testing
