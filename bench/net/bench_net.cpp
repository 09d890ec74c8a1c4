// Prints the servo pacing jitter (p50/p99/max lateness of each wake-up) at 1 kHz and 16 kHz, bare and in a
// server streaming to watchers, and the unpaced throughput of one watcher over loopback.
#include "net/client.h"
#include "net/pacer.h"
#include "net/server.h"

#include <algorithm>
#include <cstdio>
#include <thread>
#include <vector>

namespace {

using namespace vepro::net;
using namespace std::chrono;

// A program of `rows` three-axis setpoints, whatever the image says.
class SyntheticRunner : public Runner {
 public:
  explicit SyntheticRunner(size_t rows) : rows_(rows) {}
  std::optional<std::string> check(std::span<const std::byte>) override { return std::nullopt; }
  vepro::Expected<SetpointTable, std::string> run(std::span<const std::byte>) override {
    SetpointTable t;
    for (size_t i = 0; i < rows_; ++i) {
      const auto n = static_cast<int64_t>(i);
      t.values.insert(t.values.end(), {n, n, -n, n / 3, 0, 0, 0});
    }
    return t;
  }

 private:
  size_t rows_;
};

void report(const char* what, uint32_t hz, std::vector<nanoseconds>& late) {
  std::sort(late.begin(), late.end());
  auto us = [&](double q) { return duration<double, std::micro>(late[static_cast<size_t>(q * (late.size() - 1))]).count(); };
  std::printf("%-28s %6u Hz: %6zu wake-ups, lateness p50 %7.1f us, p99 %7.1f us, max %8.1f us\n", what, hz, late.size(),
              us(0.5), us(0.99), us(1.0));
}

void bare_pacer(uint32_t hz, double seconds) {
  boost::asio::io_context io;
  std::vector<nanoseconds> late;
  uint64_t ticks = 0;
  const auto total = static_cast<uint64_t>(hz * seconds);
  Pacer pacer(io, hz, [&] { return ++ticks >= total ? Pacer::Tick::kDone : Pacer::Tick::kContinue; });
  pacer.on_wake = [&](nanoseconds n) { late.push_back(n); };
  pacer.start();
  io.run();
  report("bare pacer", hz, late);
}

void serving(uint32_t hz, double seconds, int watchers) {
  const auto rows = static_cast<size_t>(hz * seconds);
  SyntheticRunner runner(rows);
  std::vector<nanoseconds> late;
  ServerOptions o;
  o.servo_hz = hz;
  o.on_pacer_wake = [&](nanoseconds n) { late.push_back(n); };  // called on the server thread only
  Server server(o, runner);
  std::thread thread([&] { server.run(); });
  const std::string address = "127.0.0.1:" + std::to_string(server.port());
  std::vector<std::thread> readers;
  std::vector<std::unique_ptr<Client>> clients;
  for (int i = 0; i < watchers; ++i) {
    clients.push_back(std::make_unique<Client>(address, ""));
    clients.back()->subscribe(0, 0);
  }
  for (auto& c : clients) {
    readers.emplace_back([&c] {
      while (!std::holds_alternative<RunEnd>(c->next_event())) {
      }
    });
  }
  Client control(address, "");
  control.upload(std::vector<std::byte>(1));
  control.run();
  for (auto& r : readers) r.join();
  server.stop();
  thread.join();
  char what[64];
  std::snprintf(what, sizeof what, "server, %d watchers", watchers);
  report(what, hz, late);
}

void unpaced_throughput(size_t rows) {
  SyntheticRunner runner(rows);
  ServerOptions o;
  o.servo_hz = 0;
  Server server(o, runner);
  std::thread thread([&] { server.run(); });
  const std::string address = "127.0.0.1:" + std::to_string(server.port());
  Client watcher(address, "");
  watcher.subscribe(0, 0);
  Client control(address, "");
  control.upload(std::vector<std::byte>(1));
  const auto start = steady_clock::now();
  control.run();
  uint64_t received = 0;
  while (true) {
    auto event = watcher.next_event();
    if (auto* b = std::get_if<Setpoints>(&event)) received += b->rows();
    if (std::holds_alternative<RunEnd>(event)) break;
  }
  const double s = duration<double>(steady_clock::now() - start).count();
  server.stop();
  thread.join();
  std::printf("unpaced stream, 1 watcher: %zu setpoints (3 axes) in %.3f s = %.2f M setpoints/s\n", size_t(received), s,
              received / s / 1e6);
}

}  // namespace

int main() {
  for (uint32_t hz : {1000u, 16000u}) bare_pacer(hz, 2.0);
  for (uint32_t hz : {1000u, 16000u}) serving(hz, 2.0, 4);
  unpaced_throughput(2'000'000);
}
