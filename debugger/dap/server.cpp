// The request loop of `vepro dap`: a reader thread queues frames, the caller's thread handles them in order.
#include "debugger/dap/server.h"

#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>

#include "debugger/dap/adapter.h"
#include "debugger/dap/framing.h"

namespace vepro::debugger::dap {

namespace {

// What the reader hands over: a frame's body, or the end of input (with the reason when it was an error).
struct Item {
  std::string body;
  bool end = false;
  std::string error;
};

struct Queue {
  std::mutex mutex;
  std::condition_variable ready;
  std::deque<Item> items;

  void push(Item item) {
    {
      std::lock_guard lock(mutex);
      items.push_back(std::move(item));
    }
    ready.notify_one();
  }
  Item pop() {
    std::unique_lock lock(mutex);
    ready.wait(lock, [this] { return !items.empty(); });
    Item item = std::move(items.front());
    items.pop_front();
    return item;
  }
};

// Whether a frame is a pause, which interrupts a running command (a short frame: bigger ones are not parsed
// twice). A disconnect or terminate waits for the command, so that a client may send requests without waiting.
bool interrupts(const std::string& body) {
  if (body.size() > 4096) return false;
  json m = json::parse(body, nullptr, false);
  if (!m.is_object() || !m.contains("command") || !m["command"].is_string()) return false;
  return m["command"] == "pause";
}

}  // namespace

int serve(std::istream& in, std::ostream& out, std::ostream& log, bool detach) {
  int seq = 0;
  Adapter adapter([&](json message) {
    message["seq"] = ++seq;
    write_frame(out, message.dump(-1, ' ', false, json::error_handler_t::replace));
  });
  auto queue = std::make_shared<Queue>();
  std::thread reader([queue, &in, flag = adapter.interrupt_flag()] {
    try {
      while (std::optional<std::string> body = read_frame(in)) {
        if (interrupts(*body)) *flag = true;
        queue->push({std::move(*body), false, ""});
      }
      queue->push({"", true, ""});
    } catch (const FrameError& e) {
      queue->push({"", true, e.what()});
    }
  });
  int status = 0;
  for (;;) {
    Item item = queue->pop();
    if (item.end) {
      if (!item.error.empty()) {
        log << "vepro dap: error: malformed frame: " << item.error << '\n';
        status = 1;
      }
      break;
    }
    json message = json::parse(item.body, nullptr, false);
    if (message.is_discarded()) {
      adapter.handle(json::object({{"type", "invalid"}}));  // an error response naming no request
      log << "vepro dap: error: a frame that is not JSON (" << item.body.size() << " bytes), ignored\n";
      continue;
    }
    if (!adapter.handle(message)) break;
  }
  if (detach) reader.detach();
  else reader.join();
  return status;
}

}  // namespace vepro::debugger::dap
