// A raw TCP client of the server tests: it does what a client may do at the TCP level (stall, dribble, flood).
#pragma once

#include "net/messages.h"
#include "net/protocol.h"

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/write.hpp>

#include <poll.h>

#include <array>
#include <chrono>
#include <optional>
#include <span>
#include <thread>
#include <vector>

namespace vepro::net {
namespace {

// A stalled watcher and a slowloris are raw sockets: they do what a client may do at the TCP level.
struct RawSocket {
  // `receive_buffer`: a small one makes a reader that stops reading stall the server's writes soon.
  explicit RawSocket(uint16_t port, int receive_buffer = 0) : socket(io) {
    socket.open(boost::asio::ip::tcp::v4());
    if (receive_buffer) socket.set_option(boost::asio::socket_base::receive_buffer_size(receive_buffer));
    socket.connect({boost::asio::ip::make_address("127.0.0.1"), port});
  }
  void send(std::span<const std::byte> bytes) { boost::asio::write(socket, boost::asio::buffer(bytes.data(), bytes.size())); }
  // The next frame (nullopt: the connection ended).
  std::optional<Frame> frame() {
    std::array<std::byte, 4096> buffer;
    boost::system::error_code ec;
    while (true) {
      if (auto f = decoder.next()) return f;
      const size_t n = socket.read_some(boost::asio::buffer(buffer), ec);
      if (ec) return std::nullopt;
      decoder.push(std::span(buffer).first(n));
    }
  }
  // The next frame within `timeout` (nullopt: none came, or the connection ended).
  std::optional<Frame> frame_within(std::chrono::milliseconds timeout) {
    const auto give_up = std::chrono::steady_clock::now() + timeout;
    std::array<std::byte, 4096> buffer;
    while (true) {
      if (auto f = decoder.next()) return f;
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(give_up - std::chrono::steady_clock::now());
      pollfd p{socket.native_handle(), POLLIN, 0};
      if (left.count() <= 0 || ::poll(&p, 1, static_cast<int>(left.count())) <= 0) return std::nullopt;
      boost::system::error_code ec;
      const size_t n = socket.read_some(boost::asio::buffer(buffer), ec);
      if (ec) return std::nullopt;
      decoder.push(std::span(buffer).first(n));
    }
  }
  // Reads frames until an error frame (returned) or the end of the connection (nullopt).
  std::optional<Error> error() {
    while (auto f = frame()) {
      if (f->type == MessageType::kError) return decode<Error>(f->payload);
    }
    return std::nullopt;
  }
  // Sends `bytes` one at a time, `pause` apart, until the server has said something; then its error.
  std::optional<Error> dribble(std::span<const std::byte> bytes, std::chrono::milliseconds pause) {
    for (const std::byte& b : bytes) {
      if (socket.available() > 0) break;
      boost::system::error_code ec;
      boost::asio::write(socket, boost::asio::buffer(&b, 1), ec);
      if (ec) break;
      std::this_thread::sleep_for(pause);
    }
    return error();
  }
  boost::asio::io_context io;
  boost::asio::ip::tcp::socket socket;
  FrameDecoder decoder;
};

std::vector<std::byte> hello_frame(const std::string& token, ClientKind kind = ClientKind::kWatcher) {
  return encode_frame(MessageType::kHello, 0, encode(Hello{kind, token}));
}

}  // namespace
}  // namespace vepro::net
