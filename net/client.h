// A blocking client of `vepro serve`: connect and authenticate, upload, run, feed, status, subscribe and stream.
#pragma once

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>

#include <chrono>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <variant>

#include "net/messages.h"
#include "net/protocol.h"

namespace vepro::net {

// The connection failed, timed out or the server broke the protocol (the message does not repeat the address).
struct ClientError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// The server answered with an error frame.
struct ServerError : ClientError {
  ServerError(ErrorCode code, const std::string& message)
      : ClientError(to_string(code) + ": " + message), code(code) {}
  ErrorCode code;
};

class Client {
 public:
  using Event = std::variant<StreamStart, Setpoints, RunEnd>;

  // Connects to "HOST:PORT" and says hello with `token` (empty: none). Every exchange but next_event() gives
  // up after `timeout`.
  Client(const std::string& address, const std::string& token,
         std::chrono::milliseconds timeout = std::chrono::seconds(10));

  // Sends the image in chunks; returns once the server accepted it.
  void upload(std::span<const std::byte> image);
  // Returns once the run has started streaming, or throws the runner's error.
  void run();
  // Returns where the new feed takes effect.
  FeedSet feed(int32_t permille);
  Status status();
  // Ends the run in progress (or the one being computed); returns once the server accepted the request.
  void stop();
  // Returns once subscribed; the run's StreamStart, Setpoints and RunEnd then arrive through next_event().
  void subscribe(uint32_t run, uint64_t from);
  // Waits without limit unless a timeout is given.
  Event next_event(std::optional<std::chrono::milliseconds> timeout = std::nullopt);
  void bye();

  // Raw access, for tests of hostile clients.
  void send_bytes(std::span<const std::byte> bytes);
  Frame receive(std::optional<std::chrono::milliseconds> timeout);

 private:
  template <class M>
  void send(const M& message);
  void expect_ok(MessageType request);
  template <class Reply>
  Reply expect();
  template <class Start>
  size_t complete(Start start, std::optional<std::chrono::milliseconds> timeout, const std::string& what);

  boost::asio::io_context io_;
  boost::asio::ip::tcp::socket socket_;
  std::chrono::milliseconds timeout_;
  FrameDecoder decoder_;
  uint32_t send_sequence_ = 0;
};

}  // namespace vepro::net
