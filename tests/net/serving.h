// The test bench of the server tests: a fake runner with a known stream, a server on its own thread, and the
// client-side helpers that read a whole stream and expect refusals.
#pragma once

#include "net/client.h"
#include "net/protocol.h"
#include "net/server.h"
#include "net/stream.h"

#include <gtest/gtest.h>

#include <atomic>
#include <optional>
#include <sstream>
#include <thread>

namespace vepro::net {
namespace {

using namespace std::chrono_literals;

// Accepts images "FAKE <rows> <axes> [<milliseconds to compute>]", "FAIL <message>", "ENDLESS" (computes until
// cancelled) and "FOREVER <axes>" (emits rows until the memory budget stops it, as the VM's sink does); the stream
// is a known function of the row index, with rapid moves and events.
class FakeRunner : public Runner {
 public:
  static std::vector<std::byte> image(const std::string& text) {
    const auto b = std::as_bytes(std::span(text.data(), text.size()));
    return {b.begin(), b.end()};
  }
  static SetpointTable expected(size_t rows, int axes) {
    SetpointTable t;
    t.axes = axes;
    for (size_t i = 0; i < rows; ++i) {
      const auto n = static_cast<int64_t>(i);
      t.values.push_back(n);
      for (int a = 0; a < axes; ++a) t.values.push_back(n * (a + 1) - 7 * a);
      t.values.push_back(0x17004E20 + n / 100);
      t.values.push_back((n % 50 < 3 ? kRapidFlag : 0) | (n % 97 == 5 ? kEventFlag : 0));
      t.values.push_back(n % 97 == 5 ? 2 * n : 0);
    }
    return t;
  }
  std::optional<std::string> check(std::span<const std::byte> bytes) override {
    const std::string text = as_text(bytes);
    for (const char* kind : {"FAKE ", "FAIL ", "ENDLESS", "FOREVER "}) {
      if (text.rfind(kind, 0) == 0) return std::nullopt;
    }
    return "byte 0: not a fake program";
    return std::nullopt;
  }
  Expected<SetpointTable, std::string> run(std::span<const std::byte> bytes, const RunLimits& limits) override {
    std::istringstream in(as_text(bytes));
    std::string kind;
    in >> kind;
    if (kind == "FAIL") return unexpected(std::string(in.str().substr(5)));
    const auto cancelled = [&] { return limits.cancel && limits.cancel->load(); };
    if (kind == "ENDLESS") {
      while (!cancelled()) std::this_thread::sleep_for(100us);
      return unexpected(std::string("cancelled"));
    }
    if (kind == "FOREVER") {
      SetpointTable t;
      in >> t.axes;
      for (int64_t n = 0; !cancelled(); ++n) {
        if ((t.values.size() + t.width()) * sizeof(int64_t) > limits.max_bytes) {
          return unexpected("more than " + std::to_string(limits.max_bytes) + " bytes (--max-run-memory) after " +
                            std::to_string(n) + " setpoints");
        }
        t.values.push_back(n);
        t.values.insert(t.values.end(), t.width() - 1, n);
      }
      return unexpected(std::string("cancelled"));
    }
    size_t rows = 0;
    int axes = 0, milliseconds = 0;
    in >> rows >> axes >> milliseconds;
    for (int i = 0; i < milliseconds && !cancelled(); ++i) std::this_thread::sleep_for(1ms);
    return expected(rows, axes);
  }

 private:
  static std::string as_text(std::span<const std::byte> bytes) {
    return std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  }
};

class Serving {
 public:
  explicit Serving(ServerOptions options) : server(std::move(options), runner), thread([this] { server.run(); }) {}
  ~Serving() {
    server.stop();
    thread.join();
  }
  std::string address() const { return "127.0.0.1:" + std::to_string(server.port()); }

  FakeRunner runner;
  Server server;
  std::thread thread;
};

ServerOptions options(uint32_t hz) {
  ServerOptions o;
  o.servo_hz = hz;
  return o;
}

struct Watched {
  uint32_t run = 0;
  int axes = 0;
  uint64_t first = 0;
  std::vector<int64_t> values;
  std::optional<RunEnd> end;
};

// Reads events until the run ends, or until `stop_after` rows when given; checks the sequence numbers run on.
inline Watched watch(Client& client, uint64_t from = 0, std::optional<size_t> stop_after = std::nullopt) {
  Watched w;
  w.first = from;
  uint64_t next = from;
  while (!w.end) {
    auto event = client.next_event(30s);
    if (auto* start = std::get_if<StreamStart>(&event)) {
      w.run = start->run;
      w.axes = start->axes;
    } else if (auto* batch = std::get_if<Setpoints>(&event)) {
      EXPECT_EQ(batch->first, next) << "a gap or a repeat in the sequence numbers";
      next = batch->first + batch->rows();
      w.values.insert(w.values.end(), batch->values.begin(), batch->values.end());
      if (stop_after && w.values.size() / batch->width >= *stop_after) return w;
    } else {
      w.end = std::get<RunEnd>(event);
    }
  }
  return w;
}

inline void wait_subscribed_then_run(const std::string& address, const std::string& program) {
  Client uploader(address, "", ClientKind::kUploader);
  uploader.upload(FakeRunner::image(program));
  uploader.run();
}

// A request the server must refuse with `code`; returns the error's text ("" when it was not refused).
template <class Request>
std::string refused(Request&& request, ErrorCode code) {
  try {
    request();
  } catch (const ServerError& e) {
    EXPECT_EQ(e.code, code) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "the request was not refused";
  return "";
}

// Reads until the server's error frame (returned) or the connection closes (nullopt).
inline std::optional<Error> error_reply(Client& c) {
  try {
    while (true) {
      Frame f = c.receive(10s);
      if (f.type == MessageType::kError) return decode<Error>(f.payload);
    }
  } catch (const ServerError&) {
    throw;
  } catch (const ClientError&) {
    return std::nullopt;
  }
}

}  // namespace
}  // namespace vepro::net
