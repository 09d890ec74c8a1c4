// The request loop of `vepro dap`: a reader thread queues frames, the caller's thread handles them in order.
#include "debugger/dap/server.h"

#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>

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

}  // namespace

Connection::Connection(std::ostream& out, std::ostream& log)
    : log_(log), adapter_([this, &out](json message) {
        message["seq"] = ++seq_;
        write_frame(out, message.dump(-1, ' ', false, json::error_handler_t::replace));
      }) {}

bool Connection::handle(const std::string& body) {
  bool deep = false;  // the parser keeps nothing below kMaxNesting, so a deep body costs no memory either
  auto shallow = [&deep](int depth, json::parse_event_t, json&) { return !(deep = deep || depth > kMaxNesting); };
  json message = json::parse(body, shallow, false);
  if (deep) {
    adapter_.refuse("a message nested deeper than " + std::to_string(kMaxNesting) + " levels");
    log_ << "vepro dap: error: a frame nested deeper than " << kMaxNesting << " levels (" << body.size() << " bytes), ignored\n";
    return true;
  }
  if (message.is_discarded()) {
    adapter_.refuse("a frame that is not JSON");
    log_ << "vepro dap: error: a frame that is not JSON (" << body.size() << " bytes), ignored\n";
    return true;
  }
  return adapter_.handle(message);
}

int serve(std::istream& in, std::ostream& out, std::ostream& log, bool detach) {
  Connection connection(out, log);
  auto queue = std::make_shared<Queue>();
  std::thread reader([queue, &in] {
    try {
      while (std::optional<std::string> body = read_frame(in)) queue->push({std::move(*body), false, ""});
      queue->push({"", true, ""});
    } catch (const FrameError& e) {
      queue->push({"", true, e.what()});
    }
  });
  int status = 0;
  for (;;) {
    Item item = queue->pop();
    if (item.end) {
      connection.close();
      if (!item.error.empty()) {
        log << "vepro dap: error: malformed frame: " << item.error << '\n';
        status = 1;
      }
      break;
    }
    if (!connection.handle(item.body)) break;
  }
  if (detach) reader.detach();
  else reader.join();
  return status;
}

}  // namespace vepro::debugger::dap
