// The blocking client: each exchange runs the client's own io_context until it completes, with heartbeats both
// ways while it waits, a deadline, and signals that end the wait.
#include "net/client.h"

#include <boost/asio/connect.hpp>
#include <boost/asio/write.hpp>

#include <array>
#include <csignal>

namespace vepro::net {
namespace asio = boost::asio;
using tcp = asio::ip::tcp;

namespace {
constexpr size_t kUploadChunk = 32 * 1024;  // well under the server's default frame limit
constexpr auto kStep = std::chrono::milliseconds(50);  // how often a wait looks at its deadlines
constexpr auto kNever = std::chrono::steady_clock::time_point::max();

std::string ms_text(std::chrono::steady_clock::duration d) {
  return std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(d).count()) + " ms";
}
}  // namespace

template <class Start>
size_t Client::complete(Start start, Clock::time_point give_up, const std::string& what, bool alive_check) {
  boost::system::error_code result = asio::error::would_block;
  size_t transferred = 0;
  start([&](const boost::system::error_code& ec, auto n) {
    result = ec;
    if constexpr (std::is_integral_v<decltype(n)>) transferred = n;
  });
  // Four heartbeat intervals of silence (at least a second) mean the server is frozen or gone.
  const auto silence = std::max<Clock::duration>(std::chrono::seconds(1), 4 * std::chrono::milliseconds(welcome_.heartbeat_ms));
  while (result == asio::error::would_block) {
    // What has arrived is taken first: after the process was stopped (SIGSTOP, Ctrl-Z) and continued, the
    // silence below is the client's own, not the server's, and the pending bytes prove the server alive.
    if (io_.stopped()) io_.restart();
    io_.poll();
    if (result != asio::error::would_block) break;
    const auto now = Clock::now();
    std::optional<ClientError> failure;
    if (interrupted_) {
      failure = ClientError("interrupted");  // thrown as Interrupted below
    } else if (now >= give_up) {
      failure = ClientError(what + ": no answer in time");
    } else if (alive_check && welcome_.heartbeat_ms && now - last_heard_ >= silence) {
      failure = ClientError(what + ": the server has sent nothing for " + ms_text(now - last_heard_) + " (frozen or gone)");
    }
    if (failure) {
      boost::system::error_code ignored;
      socket_.cancel(ignored);
      while (result == asio::error::would_block || heartbeat_writing_) {
        if (io_.stopped()) io_.restart();
        if (!io_.run_one_for(kStep)) break;
      }
      if (interrupted_) throw Interrupted(interrupted_);
      throw *failure;
    }
    if (alive_check) heartbeat_if_due(now);
    if (io_.stopped()) io_.restart();
    io_.run_one_for(std::min<Clock::duration>(kStep, give_up - now));
  }
  if (result) throw ClientError(what + ": " + result.message());
  return transferred;
}

void Client::heartbeat_if_due(Clock::time_point now) {
  // At half the server's interval, so that one late wake-up does not make the client look idle.
  if (muted_ || !welcome_.heartbeat_ms || heartbeat_writing_ || now - last_said_ < std::chrono::milliseconds(welcome_.heartbeat_ms) / 2) {
    return;
  }
  heartbeat_frame_ = encode_frame(MessageType::kHeartbeat, send_sequence_++, encode(Heartbeat{}));
  heartbeat_writing_ = true;
  last_said_ = now;
  asio::async_write(socket_, asio::buffer(heartbeat_frame_), [this](const boost::system::error_code&, size_t) {
    heartbeat_writing_ = false;  // a failure shows in the next read
  });
}

Client::Client(const std::string& address, const std::string& token, ClientKind kind, std::chrono::milliseconds timeout)
    : socket_(io_), timeout_(timeout) {
  if (token.size() > kMaxTokenBytes) {
    throw ClientError("the token is " + std::to_string(token.size()) + " bytes; the limit is " + std::to_string(kMaxTokenBytes));
  }
  const auto colon = address.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == address.size()) {
    throw ClientError("not HOST:PORT");
  }
  std::string host = address.substr(0, colon);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  boost::system::error_code ec;
  const auto endpoints = tcp::resolver(io_).resolve(host, address.substr(colon + 1), ec);
  if (ec) throw ClientError("cannot resolve the host: " + ec.message());
  complete([&](auto handler) { asio::async_connect(socket_, endpoints, handler); }, Clock::now() + timeout_, "connect", false);
  socket_.set_option(tcp::no_delay(true));
  last_heard_ = last_said_ = Clock::now();
  send(Hello{kind, token});
  // Until the welcome the heartbeat interval is unknown: the answer is waited for at most `timeout` (a wrong
  // token is answered after the server's delay, a second by default).
  welcome_ = expect<Welcome>();
}

void Client::interrupt_on_signals() {
  signals_.emplace(io_, SIGINT, SIGTERM);
  signals_->async_wait([this](const boost::system::error_code& ec, int signal) {
    if (!ec) interrupted_ = signal;
  });
}

template <class M>
void Client::send(const M& message) {
  // A heartbeat still being written goes first: two writes must not interleave.
  while (heartbeat_writing_) {
    if (io_.stopped()) io_.restart();
    io_.run_one_for(kStep);
  }
  const auto frame = encode_frame(M::type, send_sequence_++, encode(message));
  send_bytes(frame);
}

void Client::send_bytes(std::span<const std::byte> bytes) {
  complete([&](auto handler) { asio::async_write(socket_, asio::buffer(bytes.data(), bytes.size()), handler); },
           Clock::now() + timeout_, "send", false);
  last_said_ = Clock::now();
}

Frame Client::receive(std::optional<std::chrono::milliseconds> timeout) {
  const auto give_up = timeout ? Clock::now() + *timeout : kNever;
  const bool alive_check = welcome_.heartbeat_ms != 0;
  // Before the welcome there is no heartbeat to go by: the hello's answer is waited for `timeout_` at most.
  const auto limit = alive_check ? give_up : std::min(give_up, Clock::now() + timeout_);
  std::array<std::byte, 16 * 1024> buffer;
  while (true) {
    try {
      while (auto frame = decoder_.next()) {
        last_heard_ = Clock::now();
        if (frame->type != MessageType::kHeartbeat) return std::move(*frame);
      }
    } catch (const ProtocolError& e) {
      throw ClientError(e.what());
    }
    const size_t n = complete([&](auto handler) { socket_.async_read_some(asio::buffer(buffer), handler); }, limit,
                              "receive", alive_check);
    // Any byte is a sign of life: a long frame read in pieces does not look like silence between them.
    if (n > 0) last_heard_ = Clock::now();
    decoder_.push(std::span(buffer).first(n));
  }
}

template <class Reply>
Reply Client::expect() {
  const Frame frame = receive(std::nullopt);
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

void Client::subscribe(uint32_t run, uint64_t from, uint64_t instance, bool live) {
  send(Subscribe{run, from, instance, static_cast<uint8_t>(live ? kSubscribeLive : 0)});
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
