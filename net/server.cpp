// The server: sessions (read, frame, reply, stream), runs (history ring, feed control, pacer) and the acceptor,
// all on one io_context thread; only the Runner works on a thread of its own.
#include "net/server.h"

#include "net/messages.h"
#include "net/pacer.h"
#include "net/protocol.h"

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/thread_pool.hpp>
#include <boost/asio/write.hpp>

#include <algorithm>
#include <array>
#include <deque>
#include <set>
#include <stdexcept>
#include <utility>

namespace vepro::net {
namespace asio = boost::asio;
using tcp = asio::ip::tcp;
using Clock = std::chrono::steady_clock;

namespace {

constexpr size_t kReadChunk = 16 * 1024;
constexpr size_t kMaxRowsPerFrame = 4096;          // 4096 rows of 19 values: 623 KiB, under the protocol ceiling
constexpr size_t kMaxQueuedReplyBytes = 1u << 20;  // a client that sends requests without reading the replies

// The last `capacity` rows of a run, by sequence number.
class History {
 public:
  History(size_t capacity, size_t width) : capacity_(capacity), width_(width) {}
  uint64_t begin() const { return end_ > capacity_ ? end_ - capacity_ : 0; }
  uint64_t end() const { return end_; }
  void push(std::span<const int64_t> row) {
    if (values_.size() < capacity_ * width_) {
      values_.insert(values_.end(), row.begin(), row.end());
    } else {
      std::copy(row.begin(), row.end(), values_.begin() + static_cast<std::ptrdiff_t>((end_ % capacity_) * width_));
    }
    ++end_;
  }
  // Rows [from, to), all of them held.
  void copy(uint64_t from, uint64_t to, std::vector<int64_t>& out) const {
    for (uint64_t s = from; s < to; ++s) {
      const auto at = values_.begin() + static_cast<std::ptrdiff_t>((s % capacity_) * width_);
      out.insert(out.end(), at, at + static_cast<std::ptrdiff_t>(width_));
    }
  }

 private:
  size_t capacity_, width_;
  std::vector<int64_t> values_;
  uint64_t end_ = 0;
};

bool same_token(const std::string& a, const std::string& b) {
  // Compares every byte whatever the first difference, so the reply time does not reveal the token.
  unsigned diff = a.size() != b.size();
  for (size_t i = 0; i < std::max(a.size(), b.size()); ++i) {
    diff |= static_cast<unsigned char>(i < a.size() ? a[i] : 0) ^ static_cast<unsigned char>(i < b.size() ? b[i] : 0);
  }
  return diff == 0;
}

tcp::endpoint parse_listen(const std::string& listen) {
  const auto colon = listen.rfind(':');
  if (colon == std::string::npos) throw std::invalid_argument("listen address '" + listen + "' is not HOST:PORT");
  std::string host = listen.substr(0, colon);
  const std::string port = listen.substr(colon + 1);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  if (host == "localhost") host = "127.0.0.1";
  boost::system::error_code ec;
  const auto address = asio::ip::make_address(host, ec);
  if (ec) throw std::invalid_argument("listen address '" + host + "' is not an IP address");
  if (port.empty() || port.size() > 5 || !std::all_of(port.begin(), port.end(), [](char c) { return c >= '0' && c <= '9'; }) ||
      std::stoul(port) > 65535) {
    throw std::invalid_argument("listen port '" + port + "' is not a number 0..65535");
  }
  return {address, static_cast<uint16_t>(std::stoul(port))};
}

}  // namespace

class Session;

// One run: its setpoints, the feed interpolator walking them, the history ring and the pacer producing ticks.
struct RunState {
  uint32_t id = 0;
  int axes = 0;
  std::shared_ptr<const SetpointTable> table;
  FeedInterpolator interpolator;
  History history;
  std::vector<int64_t> last_row;
  std::set<Session*> subscribers;
  bool finished = false;
  RunOutcome outcome = RunOutcome::kCompleted;  // once finished
  std::string end_message;
  std::unique_ptr<Pacer> pacer;

  RunState(uint32_t id, std::shared_ptr<const SetpointTable> t, size_t history_rows)
      : id(id), axes(t->axes), table(t), interpolator(t),
        history(history_rows, t->width()) {}
  uint64_t produced() const { return history.end(); }
};

struct Server::Impl {
  Impl(ServerOptions o, Runner& r);
  ~Impl();

  void accept();
  void log(const std::string& line) const {
    if (options.log) options.log(line);
  }
  Pacer::Tick tick(RunState& run);
  void finish(RunState& run, RunOutcome outcome = RunOutcome::kCompleted, std::string message = "");
  void start_run(std::weak_ptr<Session> requester);
  // Empty when the run in progress (or being computed) ends as stopped, else why there is none to stop.
  std::optional<std::string> stop_run(const std::string& who);
  void run_ready(uint32_t id, std::weak_ptr<Session> requester, Expected<SetpointTable, std::string> result);
  Status status() const;

  // Declared first so that it is destroyed last: the handlers it still holds own sessions.
  asio::io_context io;
  ServerOptions options;
  Runner& runner;
  tcp::acceptor acceptor;
  uint16_t port = 0;
  std::set<std::shared_ptr<Session>> sessions;
  std::vector<std::byte> image;  // the last accepted upload
  ServerState state = ServerState::kIdle;
  uint32_t last_run_id = 0;
  std::shared_ptr<RunState> current;            // the latest run that produced setpoints
  std::set<Session*> waiting;                   // subscribers of the next run
  std::optional<std::string> stop_pending;      // who stopped the run being computed
  int32_t feed = kFeedMax;
  size_t flush_rows = 1;                        // a subscriber is sent a batch once this many rows are waiting
  asio::thread_pool worker{1};                  // where the Runner runs
};

class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(Server::Impl& server, tcp::socket socket)
      : server_(server), socket_(std::move(socket)), decoder_(server.options.max_frame), idle_(server.io) {
    boost::system::error_code ec;
    const auto peer = socket_.remote_endpoint(ec);
    name_ = ec ? "client" : "client " + peer.address().to_string() + ":" + std::to_string(peer.port());
  }

  void start() {
    touch();
    arm_idle();
    read();
  }

  // Refuses the connection with one error frame (too many clients).
  void refuse(ErrorCode code, const std::string& message) { fail(code, message); }

  // New rows, the end of the run, or room in the socket: send what is due.
  void pump() {
    if (closed_ || writing_) return;
    if (out_.empty() && !closing_) next_stream_frame();
    if (out_.empty()) {
      if (closing_) close();
      return;
    }
    writing_ = true;
    current_write_ = std::move(out_.front());
    out_.pop_front();
    queued_bytes_ -= current_write_.size();
    asio::async_write(socket_, asio::buffer(current_write_),
                      [self = shared_from_this()](const boost::system::error_code& ec, size_t) { self->written(ec); });
  }

  void attach(std::shared_ptr<RunState> run, uint64_t from) {
    server_.waiting.erase(this);
    run_ = std::move(run);
    cursor_ = from;
    run_->subscribers.insert(this);
    send(StreamStart{run_->id, static_cast<uint16_t>(run_->axes)});
  }

  // The run this session waited for could not start (failed) or was stopped before it streamed.
  void run_ended(uint32_t id, RunOutcome outcome, const std::string& message) {
    server_.waiting.erase(this);
    send(RunEnd{id, 0, outcome, message});
  }

  uint64_t cursor() const { return cursor_; }

  // Answers to this session's run request.
  void run_reply(const std::optional<std::string>& error) {
    if (error) {
      reject(ErrorCode::kRunFailed, *error);
    } else {
      send(Ok{MessageType::kRun});
    }
  }
  void busy(const std::string& message) { reject(ErrorCode::kBusy, message); }
  void bad_request(const std::string& message) { reject(ErrorCode::kBadRequest, message); }

  void close() {
    if (closed_) return;
    const auto self = shared_from_this();  // the server's reference goes below; this call must finish first
    closed_ = true;
    boost::system::error_code ignored;
    socket_.shutdown(tcp::socket::shutdown_both, ignored);
    socket_.close(ignored);
    idle_.cancel();
    detach();
    server_.waiting.erase(this);
    server_.log(name_ + ": disconnected");
    server_.sessions.erase(self);
  }

 private:
  // Adds a frame to the output without starting a write (for pump's own use).
  template <class M>
  void queue(const M& message) {
    out_.push_back(encode_frame(M::type, send_sequence_++, encode(message)));
    queued_bytes_ += out_.back().size();
  }

  template <class M>
  void send(const M& message) {
    queue(message);
    if (queued_bytes_ > kMaxQueuedReplyBytes) {
      server_.log(name_ + ": more than " + std::to_string(kMaxQueuedReplyBytes) + " bytes of replies unread; closing");
      close();
      return;
    }
    pump();
  }

  // Sends the error, then closes once it is written.
  void fail(ErrorCode code, const std::string& message) {
    server_.log(name_ + ": " + to_string(code) + ": " + message);
    if (closing_) return;
    send(Error{code, message});
    closing_ = true;
    pump();
  }

  void reject(ErrorCode code, const std::string& message) {
    server_.log(name_ + ": " + to_string(code) + ": " + message);
    send(Error{code, message});
  }

  void touch() { last_activity_ = Clock::now(); }

  void arm_idle() {
    idle_.expires_at(last_activity_ + server_.options.idle_timeout);
    idle_.async_wait([self = shared_from_this()](const boost::system::error_code& ec) {
      if (!ec) self->idle_check();
    });
  }

  void idle_check() {
    if (closed_) return;
    // A subscriber waiting for setpoints that are not there yet is not idle: it has nothing to say.
    const bool waiting_for_data = !writing_ && out_.empty() && !closing_ &&
                                  (server_.waiting.count(this) || (run_ && !run_->finished && cursor_ == run_->produced()));
    if (waiting_for_data) touch();
    if (Clock::now() - last_activity_ >= server_.options.idle_timeout) {
      const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(server_.options.idle_timeout).count();
      if (writing_) {
        // The client stopped reading: the error could not get through either.
        server_.log(name_ + ": " + to_string(ErrorCode::kIdle) + ": nothing read for " + std::to_string(ms) + " ms");
        close();
        return;
      }
      fail(ErrorCode::kIdle, "no traffic for " + std::to_string(ms) + " ms");
    }
    if (!closed_) arm_idle();
  }

  void read() {
    socket_.async_read_some(asio::buffer(read_buffer_),
                            [self = shared_from_this()](const boost::system::error_code& ec, size_t n) { self->received(ec, n); });
  }

  void received(const boost::system::error_code& ec, size_t n) {
    if (closed_ || closing_) return;
    if (ec) {
      close();
      return;
    }
    touch();
    decoder_.push(std::span(read_buffer_).first(n));
    try {
      while (!closed_ && !closing_) {
        auto frame = decoder_.next();
        if (!frame) break;
        handle(*frame);
      }
    } catch (const ProtocolError& e) {
      fail(ErrorCode::kBadFrame, e.what());
    }
    if (!closed_ && !closing_) read();
  }

  void written(const boost::system::error_code& ec) {
    writing_ = false;
    current_write_.clear();
    if (closed_) return;
    if (ec) {
      close();
      return;
    }
    touch();
    // Room in this subscriber's socket may let an unpaced run go on.
    if (run_ && run_->pacer) run_->pacer->resume();
    pump();
  }

  void handle(const Frame& frame) {
    if (!authenticated_ && frame.type != MessageType::kHello) {
      fail(ErrorCode::kUnauthorized, "the first message must be hello, not " + to_string(frame.type));
      return;
    }
    switch (frame.type) {
      case MessageType::kHello: return hello(decode<Hello>(frame.payload));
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

  void hello(const Hello& m) {
    if (authenticated_) throw ProtocolError("a second hello");
    if (!server_.options.token.empty() && !same_token(m.token, server_.options.token)) {
      fail(ErrorCode::kUnauthorized, m.token.empty() ? "the server needs a token" : "wrong token");
      return;
    }
    authenticated_ = true;
    server_.log(name_ + ": connected");
    send(Ok{MessageType::kHello});
  }

  void upload(UploadChunk chunk) {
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
    upload_.clear();
    if (auto why = server_.runner.check(image)) {
      reject(ErrorCode::kImageRejected, *why);
      return;
    }
    server_.image = std::move(image);
    if (server_.state != ServerState::kStarting && server_.state != ServerState::kRunning) server_.state = ServerState::kLoaded;
    server_.log(name_ + ": uploaded " + std::to_string(server_.image.size()) + " bytes");
    send(Ok{MessageType::kUpload});
  }

  void subscribe(const Subscribe& m) {
    if (run_ || server_.waiting.count(this)) {
      reject(ErrorCode::kBadRequest, "already subscribed");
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
    if (m.from > current->produced()) {
      reject(ErrorCode::kBadRequest, "from " + std::to_string(m.from) + " is beyond the " + std::to_string(current->produced()) +
                                         " setpoints run " + std::to_string(current->id) + " has produced");
      return;
    }
    if (m.from < current->history.begin()) {
      reject(ErrorCode::kLagged, "setpoint " + std::to_string(m.from) + " of run " + std::to_string(current->id) +
                                     " is no longer held; the oldest held is " + std::to_string(current->history.begin()));
      return;
    }
    server_.log(name_ + ": subscribed to run " + std::to_string(current->id) + " from " + std::to_string(m.from));
    send(Ok{MessageType::kSubscribe});
    attach(current, m.from);
  }

  void set_feed(const Feed& m) {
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

  void stop(const Stop&) {
    if (auto error = server_.stop_run(name_)) return bad_request(*error);
    send(Ok{MessageType::kStop});
  }

  // Queues the next batch of setpoints, or the run's end once everything was sent.
  void next_stream_frame() {
    if (!run_) return;
    RunState& run = *run_;
    if (cursor_ < run.history.begin()) {
      const Error lagged{ErrorCode::kLagged, "fell behind: setpoint " + std::to_string(cursor_) + " of run " +
                                                 std::to_string(run.id) + " is no longer held (the oldest held is " +
                                                 std::to_string(run.history.begin()) + ")"};
      server_.log(name_ + ": " + to_string(lagged.code) + ": " + lagged.message);
      detach();
      queue(lagged);
      closing_ = true;
      return;
    }
    const uint64_t available = run.produced() - cursor_;
    if (available == 0) {
      if (run.finished) {
        const RunEnd end{run.id, run.produced(), run.outcome, run.end_message};
        detach();
        queue(end);
      }
      return;
    }
    if (available < server_.flush_rows && !run.finished) return;
    const uint64_t rows = std::min<uint64_t>(available, kMaxRowsPerFrame);
    Setpoints batch{run.id, cursor_, static_cast<uint16_t>(run.table->width()), {}};
    batch.values.reserve(rows * run.table->width());
    run.history.copy(cursor_, cursor_ + rows, batch.values);
    cursor_ += rows;
    queue(batch);
  }

  void detach() {
    if (!run_) return;
    run_->subscribers.erase(this);
    auto run = std::move(run_);
    run_.reset();
    // This subscriber may have been the slowest one holding an unpaced run back.
    if (run->pacer) run->pacer->resume();
  }

  Server::Impl& server_;
  tcp::socket socket_;
  std::string name_;
  FrameDecoder decoder_;
  std::array<std::byte, kReadChunk> read_buffer_{};
  std::deque<std::vector<std::byte>> out_;
  size_t queued_bytes_ = 0;
  std::vector<std::byte> current_write_;
  uint32_t send_sequence_ = 0;
  bool writing_ = false;
  bool closing_ = false;  // write what is queued, then close
  bool closed_ = false;
  bool authenticated_ = false;
  asio::steady_timer idle_;
  Clock::time_point last_activity_{};
  std::vector<std::byte> upload_;
  uint64_t upload_total_ = 0;
  uint64_t upload_received_ = 0;
  enum class UploadState { kNone, kOpen, kRefused } upload_state_ = UploadState::kNone;
  std::shared_ptr<RunState> run_;
  uint64_t cursor_ = 0;
};

Server::Impl::Impl(ServerOptions o, Runner& r) : options(std::move(o)), runner(r), acceptor(io) {
  const auto endpoint = parse_listen(options.listen);
  if (!endpoint.address().is_loopback() && options.token.empty()) {
    throw std::invalid_argument("listening on " + endpoint.address().to_string() + " (not loopback) needs --token");
  }
  if (options.max_frame < 64 || options.max_frame > kMaxPayload) {
    throw std::invalid_argument("the frame limit must be 64.." + std::to_string(kMaxPayload) + " bytes");
  }
  if (options.history == 0 || options.max_clients == 0 || options.idle_timeout.count() <= 0) {
    throw std::invalid_argument("history, client limit and idle time must be positive");
  }
  flush_rows = std::max<size_t>(1, options.servo_hz / 1000);
  acceptor.open(endpoint.protocol());
  acceptor.set_option(tcp::acceptor::reuse_address(true));
  acceptor.bind(endpoint);
  acceptor.listen();
  port = acceptor.local_endpoint().port();
  accept();
}

Server::Impl::~Impl() {
  // The Runner may still be at work; its completion is then dropped with the io_context.
  worker.join();
  for (auto& s : std::vector<std::shared_ptr<Session>>(sessions.begin(), sessions.end())) s->close();
  if (current && current->pacer) current->pacer->stop();
}

void Server::Impl::accept() {
  acceptor.async_accept([this](const boost::system::error_code& ec, tcp::socket socket) {
    if (ec) {
      if (ec != asio::error::operation_aborted) log("accept: " + ec.message());
      if (acceptor.is_open()) accept();
      return;
    }
    auto session = std::make_shared<Session>(*this, std::move(socket));
    const bool full = sessions.size() >= options.max_clients;
    sessions.insert(session);
    session->start();
    if (full) session->refuse(ErrorCode::kBusy, "too many clients (the limit is " + std::to_string(options.max_clients) + ")");
    accept();
  });
}

Pacer::Tick Server::Impl::tick(RunState& run) {
  const bool unpaced = options.servo_hz == 0;
  if (unpaced) {
    // Unpaced, a run that would only repeat its position waits for a feed that moves it, and it waits for its
    // slowest subscriber rather than outrun the history.
    if (run.interpolator.holds(feed)) return Pacer::Tick::kWait;
    for (Session* s : run.subscribers) {
      if (run.produced() - s->cursor() >= options.history) return Pacer::Tick::kWait;
    }
  }
  if (!run.interpolator.next(feed, run.last_row)) {
    finish(run);
    return Pacer::Tick::kDone;
  }
  run.history.push(run.last_row);
  for (Session* s : std::vector<Session*>(run.subscribers.begin(), run.subscribers.end())) s->pump();
  return Pacer::Tick::kContinue;
}

void Server::Impl::finish(RunState& run, RunOutcome outcome, std::string message) {
  run.finished = true;
  run.outcome = outcome;
  run.end_message = std::move(message);
  if (current.get() == &run && state == ServerState::kRunning)
    state = outcome == RunOutcome::kStopped ? ServerState::kStopped : ServerState::kFinished;
  log("run " + std::to_string(run.id) + ": " + to_string(outcome) + ", " + std::to_string(run.produced()) + " setpoints" +
      (run.end_message.empty() ? "" : " (" + run.end_message + ")"));
  for (Session* s : std::vector<Session*>(run.subscribers.begin(), run.subscribers.end())) s->pump();
}

void Server::Impl::start_run(std::weak_ptr<Session> requester) {
  auto session = requester.lock();
  if (state == ServerState::kStarting || (current && !current->finished)) {
    session->busy("run " + std::to_string(state == ServerState::kStarting ? last_run_id : current->id) + " is in progress");
    return;
  }
  if (image.empty()) {
    session->bad_request("nothing has been uploaded to run");
    return;
  }
  state = ServerState::kStarting;
  const uint32_t id = ++last_run_id;
  log("run " + std::to_string(id) + ": starting");
  asio::post(worker, [this, id, requester, program = image] {
    // An exception must not end the worker thread: it becomes the run's error like any other.
    Expected<SetpointTable, std::string> result = unexpected(std::string("the runner failed"));
    try {
      result = runner.run(program);
    } catch (const std::exception& e) {
      result = unexpected("the runner failed: " + std::string(e.what()));
    }
    asio::post(io, [this, id, requester, result = std::move(result)]() mutable { run_ready(id, requester, std::move(result)); });
  });
}

std::optional<std::string> Server::Impl::stop_run(const std::string& who) {
  if (state == ServerState::kStarting) {
    // The runner cannot be interrupted; its setpoints are dropped when they arrive.
    stop_pending = "by " + who + " before it streamed";
    log("run " + std::to_string(last_run_id) + ": stop requested by " + who + " while it is computed");
    return std::nullopt;
  }
  if (!current || current->finished) return "no run is in progress";
  current->pacer->stop();
  finish(*current, RunOutcome::kStopped, "by " + who);
  return std::nullopt;
}

void Server::Impl::run_ready(uint32_t id, std::weak_ptr<Session> requester, Expected<SetpointTable, std::string> result) {
  if (stop_pending) {
    const std::string message = *std::exchange(stop_pending, std::nullopt);
    state = ServerState::kStopped;
    log("run " + std::to_string(id) + ": stopped, 0 setpoints (" + message + ")");
    for (Session* s : std::vector<Session*>(waiting.begin(), waiting.end())) s->run_ended(id, RunOutcome::kStopped, message);
    if (auto s = requester.lock()) s->run_reply("run " + std::to_string(id) + " was stopped " + message);
    return;
  }
  std::optional<std::string> error;
  if (!result) {
    error = result.error();
  } else if (auto bad = result->check()) {
    error = "the runner produced a malformed stream: " + *bad;
  }
  const auto waiters = std::vector<Session*>(waiting.begin(), waiting.end());
  if (error) {
    state = ServerState::kFailed;
    log("run " + std::to_string(id) + ": failed: " + *error);
    for (Session* s : waiters) s->run_ended(id, RunOutcome::kFailed, *error);
    if (auto s = requester.lock()) s->run_reply(error);
    return;
  }
  auto table = std::make_shared<const SetpointTable>(std::move(*result));
  auto run = std::make_shared<RunState>(id, table, options.history);
  run->last_row.assign(table->width(), 0);
  RunState* raw = run.get();
  run->pacer = std::make_unique<Pacer>(io, options.servo_hz, [this, raw] { return tick(*raw); });
  run->pacer->on_wake = options.on_pacer_wake;
  current = run;
  state = ServerState::kRunning;
  for (Session* s : waiters) s->attach(run, 0);
  if (auto s = requester.lock()) s->run_reply(std::nullopt);
  log("run " + std::to_string(id) + ": streaming " + std::to_string(table->rows()) + " setpoints");
  run->pacer->start();
}

Status Server::Impl::status() const {
  Status s{state, 0, 0, 0, feed, {}};
  if (current) {
    s.run = current->id;
    s.emitted = current->produced();
    s.sample = current->interpolator.sample();
    if (current->produced() > 0) {
      s.position.assign(current->last_row.begin() + 1, current->last_row.begin() + 1 + current->axes);
    }
  }
  return s;
}

Server::Server(ServerOptions options, Runner& runner) : impl_(std::make_unique<Impl>(std::move(options), runner)) {}
Server::~Server() = default;
uint16_t Server::port() const { return impl_->port; }
void Server::run() { impl_->io.run(); }
void Server::stop() { impl_->io.stop(); }
boost::asio::io_context& Server::io() { return impl_->io; }

}  // namespace vepro::net
