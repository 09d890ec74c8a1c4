// The blocking client: each exchange runs the client's own io_context until it completes or times out.
#include "net/client.h"

#include <boost/asio/connect.hpp>
#include <boost/asio/write.hpp>

#include <array>

namespace vepro::net {
namespace asio = boost::asio;
using tcp = asio::ip::tcp;

namespace {
constexpr size_t kUploadChunk = 32 * 1024;  // well under the server's default frame limit
}

template <class Start>
size_t Client::complete(Start start, std::optional<std::chrono::milliseconds> timeout, const std::string& what) {
  boost::system::error_code result = asio::error::would_block;
  size_t transferred = 0;
  io_.restart();
  start([&](const boost::system::error_code& ec, auto n) {
    result = ec;
    if constexpr (std::is_integral_v<decltype(n)>) transferred = n;
  });
  if (timeout) {
    io_.run_for(*timeout);
  } else {
    io_.run();
  }
  if (result == asio::error::would_block) {
    boost::system::error_code ignored;
    socket_.cancel(ignored);
    io_.restart();
    io_.run();
    throw ClientError(what + ": no answer within " + std::to_string(timeout->count()) + " ms");
  }
  if (result) throw ClientError(what + ": " + result.message());
  return transferred;
}

Client::Client(const std::string& address, const std::string& token, std::chrono::milliseconds timeout)
    : socket_(io_), timeout_(timeout) {
  const auto colon = address.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == address.size()) {
    throw ClientError("not HOST:PORT");
  }
  std::string host = address.substr(0, colon);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  boost::system::error_code ec;
  const auto endpoints = tcp::resolver(io_).resolve(host, address.substr(colon + 1), ec);
  if (ec) throw ClientError("cannot resolve the host: " + ec.message());
  complete([&](auto handler) { asio::async_connect(socket_, endpoints, handler); }, timeout_, "connect");
  socket_.set_option(tcp::no_delay(true));
  send(Hello{token});
  expect_ok(MessageType::kHello);
}

template <class M>
void Client::send(const M& message) {
  const auto frame = encode_frame(M::type, send_sequence_++, encode(message));
  send_bytes(frame);
}

void Client::send_bytes(std::span<const std::byte> bytes) {
  complete([&](auto handler) { asio::async_write(socket_, asio::buffer(bytes.data(), bytes.size()), handler); }, timeout_, "send");
}

Frame Client::receive(std::optional<std::chrono::milliseconds> timeout) {
  std::array<std::byte, 16 * 1024> buffer;
  while (true) {
    try {
      if (auto frame = decoder_.next()) return std::move(*frame);
    } catch (const ProtocolError& e) {
      throw ClientError(e.what());
    }
    const size_t n = complete([&](auto handler) { socket_.async_read_some(asio::buffer(buffer), handler); }, timeout, "receive");
    decoder_.push(std::span(buffer).first(n));
  }
}

template <class Reply>
Reply Client::expect() {
  const Frame frame = receive(timeout_);
  try {
    if (frame.type == MessageType::kError) {
      const auto error = decode<Error>(frame.payload);
      throw ServerError(error.code, error.message);
    }
    if (frame.type != Reply::type) throw ClientError("expected " + to_string(Reply::type) + ", got " + to_string(frame.type));
    return decode<Reply>(frame.payload);
  } catch (const ProtocolError& e) {
    throw ClientError(e.what());
  }
}

void Client::expect_ok(MessageType request) {
  if (expect<Ok>().request != request) throw ClientError("expected ok for " + to_string(request) + ", got the ok of another request");
}

void Client::upload(std::span<const std::byte> image) {
  size_t offset = 0;
  do {
    const auto chunk = image.subspan(offset, std::min(kUploadChunk, image.size() - offset));
    send(UploadChunk{image.size(), offset, {chunk.begin(), chunk.end()}});
    offset += chunk.size();
  } while (offset < image.size());
  expect_ok(MessageType::kUpload);
}

void Client::run() {
  send(Run{});
  expect_ok(MessageType::kRun);
}

FeedSet Client::feed(int32_t permille) {
  send(Feed{permille});
  return expect<FeedSet>();
}

Status Client::status() {
  send(StatusQuery{});
  return expect<Status>();
}

void Client::stop() {
  send(Stop{});
  expect_ok(MessageType::kStop);
}


void Client::subscribe(uint32_t run, uint64_t from) {
  send(Subscribe{run, from});
  expect_ok(MessageType::kSubscribe);
}

Client::Event Client::next_event(std::optional<std::chrono::milliseconds> timeout) {
  const Frame frame = receive(timeout);
  try {
    switch (frame.type) {
      case MessageType::kStreamStart: return decode<StreamStart>(frame.payload);
      case MessageType::kSetpoints: return decode<Setpoints>(frame.payload);
      case MessageType::kRunEnd: return decode<RunEnd>(frame.payload);
      case MessageType::kError: {
        const auto error = decode<Error>(frame.payload);
        throw ServerError(error.code, error.message);
      }
      default: throw ClientError("unexpected " + to_string(frame.type) + " in a setpoint stream");
    }
  } catch (const ProtocolError& e) {
    throw ClientError(e.what());
  }
}

void Client::bye() { send(Bye{}); }

}  // namespace vepro::net
