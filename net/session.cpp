// One connection of the server: reading and checking frames, the hello and its limits, requests, replies and the
// setpoint stream with its back-pressure, and the deadlines (handshake, wrong token, idle, heartbeat, stalls).
#include "net/server_impl.h"

#include <boost/asio/write.hpp>

#include <algorithm>

namespace vepro::net {
namespace asio = boost::asio;
using tcp = asio::ip::tcp;

namespace {

constexpr size_t kMaxRowsPerFrame = 4096;          // 4096 rows of 19 values: 623 KiB, under the protocol ceiling
constexpr size_t kMaxQueuedReplyBytes = 1u << 20;  // a client that sends requests without reading the replies
constexpr uint32_t kMaxHelloPayload = 1 + kMaxTokenBytes;  // before hello nothing longer is buffered
// The kernel's send buffer of a watcher: the history ring is the buffer a slow watcher gets, so that a stalled one
// lags out of it soon and 64 watchers do not hold up to 4 MiB of socket memory each.
constexpr int kWatcherSendBuffer = 256 * 1024;

bool same_token(const std::string& a, const std::string& b) {
  // Compares every byte whatever the first difference, so the reply time does not reveal the token.
  unsigned diff = a.size() != b.size();
  for (size_t i = 0; i < std::max(a.size(), b.size()); ++i) {
    diff |= static_cast<unsigned char>(i < a.size() ? a[i] : 0) ^ static_cast<unsigned char>(i < b.size() ? b[i] : 0);
  }
  return diff == 0;
}

std::string ms_text(std::chrono::milliseconds d) { return std::to_string(d.count()) + " ms"; }

}  // namespace

Session::Session(Server::Impl& server, tcp::socket socket)
    : server_(server), socket_(std::move(socket)), decoder_(kMaxHelloPayload), timer_(server.io), judge_timer_(server.io) {
  boost::system::error_code ec;
  const auto peer = socket_.remote_endpoint(ec);
  address_ = ec ? "unknown" : peer.address().to_string();
  name_ = ec ? "client" : "client " + address_ + ":" + std::to_string(peer.port());
}

bool Session::silent() {
  if (received_any_) return false;
  boost::system::error_code ec;
  const size_t pending = socket_.available(ec);
  return ec || pending == 0;
}

void Session::start() {
  connected_ = last_frame_ = last_sent_ = Clock::now();
  arm_check();
  read();
}

template <class M>
void Session::queue(const M& message) {
  out_.push_back(encode_frame(M::type, send_sequence_++, encode(message)));
  queued_bytes_ += out_.back().size();
}

template <class M>
void Session::send(const M& message) {
  queue(message);
  if (queued_bytes_ > kMaxQueuedReplyBytes) {
    server_.log(name_ + ": more than " + std::to_string(kMaxQueuedReplyBytes) + " bytes of replies unread; closing");
    close();
    return;
  }
  pump();
}

void Session::fail(ErrorCode code, const std::string& message) {
  server_.log(name_ + ": " + to_string(code) + ": " + message);
  if (closing_ || closed_) return;
  send(Error{code, message});
  closing_ = true;
  pump();
}

void Session::reject(ErrorCode code, const std::string& message) {
  server_.log(name_ + ": " + to_string(code) + ": " + message);
  send(Error{code, message});
}

void Session::pump() {
  if (closed_ || writing_) return;
  if (out_.empty() && !closing_) next_stream_frame();
  if (out_.empty()) {
    if (closing_) close();
    return;
  }
  writing_ = true;
  write_started_ = last_sent_ = Clock::now();
  current_write_ = std::move(out_.front());
  out_.pop_front();
  queued_bytes_ -= current_write_.size();
  asio::async_write(socket_, asio::buffer(current_write_),
                    [self = shared_from_this()](const boost::system::error_code& ec, size_t) { self->written(ec); });
}

void Session::attach(std::shared_ptr<RunState> run, uint64_t from) {
  server_.waiting.erase(this);
  run_ = std::move(run);
  cursor_ = from;
  run_->subscribers.insert(this);
  send(StreamStart{server_.instance, run_->id, static_cast<uint16_t>(run_->axes), from});
}

void Session::run_ended(uint32_t id, RunOutcome outcome, const std::string& message) {
  server_.waiting.erase(this);
  send(RunEnd{server_.instance, id, 0, outcome, message});
}

bool Session::stalled(Clock::time_point now) const {
  return writing_ && now - write_started_ >= server_.options.stall_timeout;
}

void Session::cut_lagged(const RunState& run) {
  const Error lagged{ErrorCode::kLagged, "fell behind: setpoint " + std::to_string(cursor_) + " of run " +
                                             std::to_string(run.id) + " is no longer held (the oldest held is " +
                                             std::to_string(run.history.begin()) + ")"};
  server_.log(name_ + ": " + to_string(lagged.code) + ": " + lagged.message);
  detach();
  queue(lagged);
  closing_ = true;
  cut_at_ = Clock::now();
}

void Session::run_reply(const std::optional<std::string>& error) {
  if (error) {
    reject(ErrorCode::kRunFailed, *error);
  } else {
    send(Ok{MessageType::kRun});
  }
}

void Session::close() {
  if (closed_) return;
  const auto self = shared_from_this();  // the server's reference goes below; this call must finish first
  closed_ = true;
  boost::system::error_code ignored;
  socket_.shutdown(tcp::socket::shutdown_both, ignored);
  socket_.close(ignored);
  timer_.cancel();
  judge_timer_.cancel();
  detach();
  server_.waiting.erase(this);
  server_.forget(*this);
  if (kind_) server_.log(name_ + ": disconnected");
  server_.sessions.erase(self);
}

void Session::arm_check() {
  timer_.expires_after(server_.check_period);
  timer_.async_wait([self = shared_from_this()](const boost::system::error_code& ec) {
    if (!ec) self->check();
  });
}

// Every deadline of the connection, looked at a few times per the shortest of them.
void Session::check() {
  if (closed_) return;
  const auto now = Clock::now();
  const ServerOptions& o = server_.options;
  if (reject_at_ && now >= *reject_at_) {
    reject_at_.reset();
    fail(ErrorCode::kUnauthorized, "wrong token");
  } else if (!kind_ && !closing_ && !reading_paused() && now - connected_ >= o.handshake_timeout) {
    fail(ErrorCode::kUnauthorized, "no complete hello within " + ms_text(o.handshake_timeout));
  }
  if (writing_ && now - write_started_ >= o.idle_timeout) {
    // The client stopped reading: no error frame could get through either.
    server_.log(name_ + ": " + to_string(ErrorCode::kIdle) + ": nothing read for " + ms_text(o.idle_timeout));
    return close();
  }
  if (cut_at_ && writing_ && now - *cut_at_ >= o.stall_timeout) {
    server_.log(name_ + ": the lagged error could not be written within " + ms_text(o.stall_timeout) + "; closing");
    return close();
  }
  if (kind_ && !closing_) {
    if (now - last_frame_ >= o.idle_timeout && writing_) {
      // Silent and not reading (a frozen client): the error frame would wait behind the write in flight, which
      // may not complete for another idle time; the connection ends at the idle time.
      server_.log(name_ + ": " + to_string(ErrorCode::kIdle) + ": no frame for " + ms_text(o.idle_timeout) +
                  " and a write pending for " + ms_text(std::chrono::duration_cast<std::chrono::milliseconds>(now - write_started_)));
      return close();
    }
    if (now - last_frame_ >= o.idle_timeout) {
      fail(ErrorCode::kIdle, "no frame for " + ms_text(o.idle_timeout));
    } else if (!writing_ && out_.empty() && now - last_sent_ >= o.heartbeat) {
      send(Heartbeat{});
    }
  }
  // A stalled subscriber stops holding an unpaced run back; the run goes on and it lags out of the history.
  if (run_ && run_->pacer && stalled(now)) run_->pacer->resume();
  if (!closed_) arm_check();
}

void Session::read() {
  socket_.async_read_some(asio::buffer(read_buffer_),
                          [self = shared_from_this()](const boost::system::error_code& ec, size_t n) { self->received(ec, n); });
}

void Session::received(const boost::system::error_code& ec, size_t n) {
  if (closed_ || closing_) return;
  if (ec) {
    close();
    return;
  }
  received_any_ = received_any_ || n > 0;
  decoder_.push(std::span(read_buffer_).first(n));
  process();
}

void Session::process() {
  try {
    while (!closed_ && !closing_ && !reading_paused()) {
      auto frame = decoder_.next();
      if (!frame) break;
      last_frame_ = Clock::now();  // only whole frames count against the idle time
      handle(*frame);
    }
  } catch (const ProtocolError& e) {
    fail(ErrorCode::kBadFrame, e.what());
  }
  // A connection waiting for the answer to its hello reads no more: what it sends stays in its socket.
  if (!closed_ && !closing_ && !reading_paused()) read();
}

void Session::written(const boost::system::error_code& ec) {
  writing_ = false;
  current_write_.clear();
  if (closed_) return;
  if (ec) {
    close();
    return;
  }
  // Room in this subscriber's socket may let an unpaced run go on.
  if (run_ && run_->pacer) run_->pacer->resume();
  pump();
}

bool Session::allowed(MessageType type) const {
  const bool control = role_ == Role::kControl;
  switch (type) {
    case MessageType::kStatusQuery:
    case MessageType::kHeartbeat:
    case MessageType::kBye: return true;
    case MessageType::kSubscribe: return kind_ == ClientKind::kWatcher;
    case MessageType::kFeed:
    case MessageType::kStop:
    case MessageType::kRun: return control && kind_ != ClientKind::kWatcher;
    case MessageType::kUpload: return kind_ == ClientKind::kUploader;
    default: return true;  // server messages: refused as a protocol error in handle()
  }
}

void Session::handle(const Frame& frame) {
  if (!kind_ && frame.type != MessageType::kHello) {
    fail(ErrorCode::kUnauthorized, "the first message must be hello, not " + to_string(frame.type));
    return;
  }
  if (kind_ && !allowed(frame.type)) {
    reject(ErrorCode::kForbidden, (role_ == Role::kWatch ? "the watch token does not allow " : "a " + to_string(*kind_) +
                                   " connection may not send ") + to_string(frame.type));
    return;
  }
  switch (frame.type) {
    case MessageType::kHello: return hello(decode<Hello>(frame.payload));
    case MessageType::kHeartbeat: decode<Heartbeat>(frame.payload); return;
    case MessageType::kUpload: return upload(decode<UploadChunk>(frame.payload));
    case MessageType::kRun: decode<Run>(frame.payload); return server_.start_run(weak_from_this());
    case MessageType::kSubscribe: return subscribe(decode<Subscribe>(frame.payload));
    case MessageType::kFeed: return set_feed(decode<Feed>(frame.payload));
    case MessageType::kStatusQuery: decode<StatusQuery>(frame.payload); return send(server_.status());
    case MessageType::kStop: return stop(decode<Stop>(frame.payload));
    case MessageType::kBye:
      decode<Bye>(frame.payload);
      closing_ = true;
      return pump();
    default: throw ProtocolError(to_string(frame.type) + " is a server message; clients may not send it");
  }
}

void Session::hello(const Hello& m) {
  if (kind_ || parked_hello_) throw ProtocolError("a second hello");
  const ServerOptions& o = server_.options;
  if (!o.token.empty() && !m.token.empty()) {
    // Every token is a guess until judged: the address's budget is spent when the hello arrives, whether the
    // token is right or wrong, so a client that does not wait for answers guesses no faster.
    const auto now = Clock::now();
    const auto turn = server_.book_guess(address_, now);
    if (!turn) {
      return fail(ErrorCode::kBusy, "more than " + std::to_string(o.guess_rate) + " tokens per second from " + address_ +
                                        " (and a burst of " + std::to_string(o.guess_burst) + "); try again later");
    }
    if (*turn > now) {
      parked_hello_ = m;
      judge_at_ = *turn;
      server_.log(name_ + ": hello beyond the token budget of " + address_ + "; judged in " +
                  ms_text(std::chrono::duration_cast<std::chrono::milliseconds>(*turn - now)));
      judge_timer_.expires_at(*turn);
      judge_timer_.async_wait([self = shared_from_this()](const boost::system::error_code& ec) {
        if (ec || self->closed_ || self->closing_) return;
        self->judge_at_.reset();
        const Hello parked = *self->parked_hello_;
        self->judge(parked);
        self->process();
      });
      return;
    }
  }
  judge(m);
}

void Session::judge(const Hello& m) {
  const ServerOptions& o = server_.options;
  std::optional<Role> role;
  if (o.token.empty()) {
    role = Role::kControl;
  } else if (same_token(m.token, o.token)) {
    role = Role::kControl;
  } else if (!o.watch_token.empty() && same_token(m.token, o.watch_token)) {
    role = Role::kWatch;
  }
  if (!role) {
    if (m.token.empty()) return fail(ErrorCode::kUnauthorized, "the server needs a token");
    // A wrong token is answered late, and the connection keeps its unauthenticated slot until then.
    reject_at_ = Clock::now() + o.wrong_token_delay;
    server_.log(name_ + ": wrong token; answering in " + ms_text(o.wrong_token_delay));
    return;
  }
  if (!o.token.empty()) server_.refund_guess(address_);
  if (*role == Role::kWatch && m.kind == ClientKind::kUploader) {
    return fail(ErrorCode::kUnauthorized, "the watch token does not allow uploading");
  }
  if (!server_.admit(*this, m.kind, *role)) return;
  kind_ = m.kind;
  role_ = *role;
  if (m.kind == ClientKind::kWatcher) {
    boost::system::error_code ignored;
    socket_.set_option(tcp::socket::send_buffer_size(kWatcherSendBuffer), ignored);
  }
  decoder_.set_max_payload(o.max_frame);
  server_.log(name_ + ": connected as " + to_string(m.kind) + " (" + to_string(*role) + " token)");
  send(Welcome{server_.instance, *role, static_cast<uint32_t>(o.heartbeat.count())});
}

void Session::upload(UploadChunk chunk) {
  if (chunk.offset == 0) {
    upload_.clear();
    upload_total_ = chunk.total;
    upload_received_ = 0;
    upload_state_ = UploadState::kOpen;
    if (chunk.total > server_.options.max_image) {
      upload_state_ = UploadState::kRefused;
      reject(ErrorCode::kLimit, "image of " + std::to_string(chunk.total) + " bytes exceeds the limit of " +
                                    std::to_string(server_.options.max_image));
      return;
    }
  } else if (upload_state_ == UploadState::kRefused) {
    return;  // the rest of a refused upload: the client already has its one answer
  } else if (upload_state_ == UploadState::kNone || chunk.total != upload_total_ || chunk.offset != upload_received_) {
    upload_state_ = UploadState::kRefused;
    upload_.clear();
    reject(ErrorCode::kBadRequest, "upload chunk at byte " + std::to_string(chunk.offset) + " of " +
                                       std::to_string(chunk.total) + " does not continue an upload");
    return;
  }
  upload_received_ += chunk.data.size();
  upload_.insert(upload_.end(), chunk.data.begin(), chunk.data.end());
  if (upload_received_ < upload_total_) return;
  upload_state_ = UploadState::kNone;
  auto image = std::move(upload_);
  upload_ = {};
  if (auto why = server_.runner.check(image)) {
    reject(ErrorCode::kImageRejected, *why);
    return;
  }
  server_.image = std::move(image);
  if (server_.state != ServerState::kStarting && server_.state != ServerState::kRunning) server_.state = ServerState::kLoaded;
  server_.log(name_ + ": uploaded " + std::to_string(server_.image.size()) + " bytes");
  send(Ok{MessageType::kUpload});
}

void Session::subscribe(const Subscribe& m) {
  if (run_ || server_.waiting.count(this)) {
    reject(ErrorCode::kBadRequest, "already subscribed");
    return;
  }
  if (m.instance != 0 && m.instance != server_.instance) {
    // Run ids restart in every server process: this run id names another program's run now.
    fail(ErrorCode::kGone, "run " + std::to_string(m.run) + " of server instance " + instance_text(m.instance) +
                               " is gone: this is instance " + instance_text(server_.instance) +
                               " (the server restarted); its setpoints cannot be resumed");
    return;
  }
  const bool live = m.flags & kSubscribeLive;
  if (live && m.from != 0) {
    reject(ErrorCode::kBadRequest, "a live subscription starts at the newest setpoint; it takes no from");
    return;
  }
  const auto& current = server_.current;
  const bool current_live = current && !current->finished;
  if (m.run == 0 && !current_live) {
    if (m.from != 0) {
      reject(ErrorCode::kBadRequest, "from " + std::to_string(m.from) + " needs the run id it belongs to");
      return;
    }
    server_.waiting.insert(this);
    server_.log(name_ + ": subscribed to the next run");
    send(Ok{MessageType::kSubscribe});
    return;
  }
  if (m.run != 0 && (!current || current->id != m.run)) {
    reject(ErrorCode::kBadRequest, "run " + std::to_string(m.run) + " is not held; the server holds " +
                                       (current ? "run " + std::to_string(current->id) : std::string("no run")));
    return;
  }
  const uint64_t from = live ? current->produced() : m.from;
  if (from > current->produced()) {
    reject(ErrorCode::kBadRequest, "from " + std::to_string(from) + " is beyond the " + std::to_string(current->produced()) +
                                       " setpoints run " + std::to_string(current->id) + " has produced");
    return;
  }
  if (from < current->history.begin()) {
    reject(ErrorCode::kLagged, "setpoint " + std::to_string(from) + " of run " + std::to_string(current->id) +
                                   " is no longer held; the oldest held is " + std::to_string(current->history.begin()) +
                                   " (a live subscription joins at the newest)");
    return;
  }
  server_.log(name_ + ": subscribed to run " + std::to_string(current->id) + " from " + std::to_string(from) +
              (live ? " (live)" : ""));
  send(Ok{MessageType::kSubscribe});
  attach(current, from);
}

void Session::set_feed(const Feed& m) {
  server_.feed = m.permille;
  // Ticks run on this thread too, so the next one is the first at the new feed.
  FeedSet reply{0, 0, m.permille};
  const auto& run = server_.current;
  if (run && !run->finished) {
    reply.run = run->id;
    reply.from = run->produced();
    // An unpaced run paused at feed 0 (or at the start going back) goes on.
    if (run->pacer) run->pacer->resume();
  }
  server_.log(name_ + ": feed " + std::to_string(m.permille) + " per mille" +
              (reply.run ? " from setpoint " + std::to_string(reply.from) + " of run " + std::to_string(reply.run) : ""));
  send(reply);
}

void Session::stop(const Stop&) {
  if (auto error = server_.stop_run(name_)) return bad_request(*error);
  send(Ok{MessageType::kStop});
}

// Queues the next batch of setpoints, or the run's end once everything was sent.
void Session::next_stream_frame() {
  if (!run_) return;
  RunState& run = *run_;
  if (cursor_ < run.history.begin()) return cut_lagged(run);
  const uint64_t available = run.produced() - cursor_;
  if (available == 0) {
    if (run.finished) {
      const RunEnd end{server_.instance, run.id, run.produced(), run.outcome, run.end_message};
      detach();
      queue(end);
    }
    return;
  }
  if (available < server_.flush_rows && !run.finished) return;
  const uint64_t rows = std::min<uint64_t>(available, kMaxRowsPerFrame);
  Setpoints batch{run.id, cursor_, static_cast<uint16_t>(run.width), {}};
  batch.values.reserve(rows * run.width);
  run.history.copy(cursor_, cursor_ + rows, batch.values);
  cursor_ += rows;
  queue(batch);
}

void Session::detach() {
  if (!run_) return;
  run_->subscribers.erase(this);
  auto run = std::move(run_);
  run_.reset();
  // This subscriber may have been the slowest one holding an unpaced run back.
  if (run->pacer) run->pacer->resume();
}

}  // namespace vepro::net
