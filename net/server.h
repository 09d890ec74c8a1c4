// `vepro serve`'s server: one Boost.Asio thread that takes uploads, runs them through an injected Runner and
// streams the setpoints to every subscriber at the servo rate, with feed override and status (docs/protocol.md).
#pragma once

#include <boost/asio/io_context.hpp>

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "net/stream.h"

namespace vepro::net {

struct ServerOptions {
  std::string listen = "127.0.0.1:0";  // IP literal (or localhost) and port; port 0 picks a free one
  std::string token;                    // required of clients when set; required to listen beyond loopback
  uint32_t servo_hz = 1000;             // setpoints per second; 0 = unpaced, as fast as the slowest subscriber
  uint32_t max_frame = 64 * 1024;       // largest payload accepted from a client
  uint64_t max_image = 16u << 20;       // largest program image
  size_t max_clients = 16;
  std::chrono::milliseconds idle_timeout{30'000};
  size_t history = 1u << 18;            // setpoints of a run kept for slow and resuming subscribers
  std::function<void(const std::string&)> log;  // one line per connection event or client error; may be empty
  std::function<void(std::chrono::nanoseconds)> on_pacer_wake;  // how late each servo wake-up was (benchmarks)
};

class Server {
 public:
  // Binds the listening socket. Throws std::invalid_argument for a bad option (an address that is not an IP,
  // a non-loopback address without a token) and boost::system::system_error when the address cannot be bound.
  Server(ServerOptions options, Runner& runner);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  uint16_t port() const;
  // Serves on the calling thread until stop().
  void run();
  // Safe from any thread and from a signal handler posted to io().
  void stop();
  boost::asio::io_context& io();

  struct Impl;  // defined in server.cpp, where the sessions reach it too

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace vepro::net
