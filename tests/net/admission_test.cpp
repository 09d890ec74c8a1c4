// Admission under attack: a watch-token flood of controllers, a same-address reconnect storm with slowloris,
// and token guessing that does not wait for answers; each counts what the legitimate clients got.
#include "tests/net/raw_socket.h"
#include "tests/net/serving.h"

#include <gtest/gtest.h>

#include <deque>
#include <mutex>

namespace vepro::net {
namespace {

template <class Ready>
bool wait_for_log(Ready ready, std::chrono::milliseconds limit) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (!ready()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(5ms);
  }
  return true;
}

// A watch-token client opening controller connections in a loop cannot take a control-token client's slot:
// every feed, status and the final stop of the control panel get through.
TEST(Admission, AWatchTokenFloodOfControllersCannotRefuseAControlTokenStop) {
  ServerOptions o = options(1000);
  o.token = "control";
  o.watch_token = "look";
  o.max_controllers = 2;
  Serving s(o);
  Client uploader(s.address(), "control", ClientKind::kUploader);
  Client panel0(s.address(), "control", ClientKind::kController);
  panel0.feed(0);  // the run holds its first setpoint until stopped
  uploader.upload(FakeRunner::image("FAKE 1000 2"));
  uploader.run();
  std::atomic<bool> done{false};
  std::atomic<int> flood_connections{0}, flood_replaced{0};
  std::thread flood([&] {
    std::deque<std::unique_ptr<Client>> held;  // the flood keeps its newest connections open
    while (!done) {
      try {
        held.push_back(std::make_unique<Client>(s.address(), "look", ClientKind::kController));
        ++flood_connections;
        held.back()->status();
      } catch (const ServerError& e) {
        if (e.code == ErrorCode::kBusy) ++flood_replaced;
      } catch (const ClientError&) {
      }
      if (held.size() > 4) held.pop_front();
    }
  });
  while (flood_connections < 20) std::this_thread::sleep_for(1ms);
  int served = 0;
  for (int i = 0; i < 25; ++i) {
    Client panel(s.address(), "control", ClientKind::kController);
    EXPECT_EQ(panel.feed(0).run, 1u);
    EXPECT_EQ(panel.status().state, ServerState::kRunning);
    ++served;
  }
  Client last(s.address(), "control", ClientKind::kController);
  last.stop();
  EXPECT_EQ(last.status().state, ServerState::kStopped);
  done = true;
  flood.join();
  EXPECT_EQ(served, 25);
  EXPECT_GE(flood_connections.load(), 20);
  EXPECT_GT(flood_replaced.load() + flood_connections.load(), 25) << "the flood ran alongside every control call";
}

// One address opens silent connections as fast as it can and keeps its newest ones open, while slowloris
// connections dribble a byte at a time; clients from the same address that say hello at once are served.
TEST(Admission, ASameAddressReconnectStormAndSlowlorisDoNotRefuseRealClients) {
  ServerOptions o = options(1000);
  o.token = "s3cret";
  o.max_unauthenticated = 8;
  o.handshake_timeout = 3000ms;
  Serving s(o);
  std::atomic<bool> done{false};
  std::atomic<int> storm_connections{0};
  std::vector<std::thread> storm;
  for (int t = 0; t < 2; ++t) {
    storm.emplace_back([&] {
      std::deque<std::unique_ptr<RawSocket>> held;
      while (!done) {
        try {
          held.push_back(std::make_unique<RawSocket>(s.server.port()));
          ++storm_connections;
        } catch (const std::exception&) {
        }
        if (held.size() > 32) held.pop_front();  // reconnects: the oldest closes, a new one opens
        // Paced a little: unpaced, the storm fills the kernel's accept queue (thousands of connections the
        // server has not yet accepted), and every call waits in it for minutes; eviction is what is tested, and
        // 64 silent connections held always exceed the address's 8.
        std::this_thread::sleep_for(1ms);
      }
    });
  }
  std::thread loris([&] {
    const auto hello = hello_frame("s3cret");
    std::vector<std::unique_ptr<RawSocket>> slow;
    for (int i = 0; i < 10; ++i) slow.push_back(std::make_unique<RawSocket>(s.server.port()));
    for (size_t b = 0; !done; b = (b + 1) % (hello.size() - 1)) {
      for (auto& l : slow) {
        boost::system::error_code ec;
        boost::asio::write(l->socket, boost::asio::buffer(&hello[b], 1), ec);
      }
      std::this_thread::sleep_for(300ms);
    }
  });
  while (storm_connections < 200) std::this_thread::sleep_for(1ms);
  int served = 0, refused = 0;
  std::string first_refusal;
  const int calls = 1000;
  for (int i = 0; i < calls; ++i) {
    try {
      if (i % 2 == 0) {
        Client c(s.address(), "s3cret", ClientKind::kController);
        c.status();
      } else {
        // A real client that is descheduled between its connect and its hello (a loaded machine, a process
        // starting up): 5 ms, within the grace, while the storm opens dozens of connections.
        RawSocket c(s.server.port());
        std::this_thread::sleep_for(5ms);
        c.send(hello_frame("s3cret", ClientKind::kController));
        c.send(encode_frame(MessageType::kStatusQuery, 1, encode(StatusQuery{})));
        const auto welcome = c.frame_within(10s), status = c.frame_within(10s);
        if (!welcome || welcome->type != MessageType::kWelcome || !status || status->type != MessageType::kStatus) {
          throw ClientError(welcome && welcome->type == MessageType::kError ? decode<Error>(welcome->payload).message
                                                                            : "no welcome and status");
        }
      }
      ++served;
    } catch (const std::exception& e) {  // a refusal, or the connection closed under the raw client
      if (!refused++) first_refusal = e.what();
    }
  }
  const int storm_total = storm_connections;
  done = true;
  for (auto& t : storm) t.join();
  loris.join();
  EXPECT_GE(storm_total, 2000) << "the storm ran alongside the calls";
  EXPECT_GE(served, calls * 999 / 1000) << refused << " refused, the first: " << first_refusal;
}

// A client that never waits for answers fires hellos with guessed tokens as fast as it can: the server judges at
// most the burst plus the rate per second, and a right token sent behind them waits its turn like a wrong one.
TEST(Admission, TokenGuessesAreLimitedWhenTheHelloArrives) {
  ServerOptions o = options(1000);
  o.token = "s3cret";
  o.guess_rate = 8;
  o.guess_burst = 8;
  o.wrong_token_delay = 200ms;
  o.max_unauthenticated = 400;  // every guess keeps its connection until answered
  std::mutex mutex;
  int judged_wrong = 0, judged_right = 0;
  o.log = [&](const std::string& line) {
    std::lock_guard lock(mutex);
    if (line.find(": wrong token; answering") != std::string::npos) ++judged_wrong;
    if (line.find(": connected as") != std::string::npos) ++judged_right;
  };
  Serving s(o);
  const auto started = std::chrono::steady_clock::now();
  std::vector<std::unique_ptr<RawSocket>> guesses;
  const auto guess = [&](int i) {
    guesses.push_back(std::make_unique<RawSocket>(s.server.port()));
    guesses.back()->send(hello_frame("guess" + std::to_string(i)));
  };
  // 24 guesses spend the burst and book the next two seconds; the right token behind them waits its turn.
  for (int i = 0; i < 24; ++i) guess(i);
  const auto right_sent = std::chrono::steady_clock::now();
  Client right(s.address(), "s3cret", ClientKind::kController);
  const auto right_waited = std::chrono::steady_clock::now() - right_sent;
  EXPECT_EQ(right.status().state, ServerState::kIdle);
  // Then a flood that does not wait: what lies beyond the handshake time is refused without being judged.
  for (int i = 24; i < 324; ++i) guess(i);
  int refused_unjudged = 0, answered = 0;
  for (auto& g : guesses) {
    if (auto e = g->frame_within(10s); e && e->type == MessageType::kError) {
      ++answered;
      if (decode<Error>(e->payload).message.find("tokens per second") != std::string::npos) ++refused_unjudged;
    }
  }
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::lock_guard lock(mutex);
  EXPECT_EQ(judged_right, 1);
  EXPECT_EQ(answered, 324) << "every guess is answered";
  // Counted at the hello: the burst, then 8 per second of the time the flood and its answers took.
  EXPECT_LE(judged_wrong + judged_right, 8 + static_cast<int>(8 * elapsed) + 1) << "in " << elapsed << " s";
  EXPECT_GT(refused_unjudged, 200);
  // 17 turns of 1/8 s lie before the right token's (a lower bound: load only makes it later).
  EXPECT_GE(right_waited, 2000ms);
}

// A watcher that freezes (reads and sends nothing) is closed at the idle time, even though its socket filled
// up and a write has been pending since long before.
TEST(Admission, AFrozenWatcherIsClosedAtTheIdleTime) {
  ServerOptions o = options(1000);
  o.idle_timeout = 6000ms;
  o.heartbeat = 500ms;
  std::mutex mutex;
  std::optional<std::chrono::steady_clock::time_point> closed_at;
  std::string close_line;
  o.log = [&](const std::string& line) {
    std::lock_guard lock(mutex);
    if (!closed_at && line.find("idle") != std::string::npos) closed_at = std::chrono::steady_clock::now(), close_line = line;
  };
  Serving s(o);
  RawSocket frozen(s.server.port(), 4096);
  frozen.send(hello_frame(""));
  ASSERT_TRUE(frozen.frame_within(10s));  // welcome
  frozen.send(encode_frame(MessageType::kSubscribe, 1, encode(Subscribe{0, 0, 0, 0})));
  const auto subscribed = std::chrono::steady_clock::now();
  wait_subscribed_then_run(s.address(), "FAKE 60000 15");  // 152 bytes a row: the socket fills within seconds
  ASSERT_TRUE(wait_for_log([&] { std::lock_guard lock(mutex); return closed_at.has_value(); }, 20s));
  {
    std::lock_guard lock(mutex);
    EXPECT_NE(close_line.find("a write pending for"), std::string::npos) << close_line;
    EXPECT_GE(*closed_at - subscribed, 6000ms);
    // Without this, the close waits for the pending write's own idle time: 6 s after the socket filled.
    EXPECT_LT(*closed_at - subscribed, 7500ms) << close_line;
  }
  Client(s.address(), "", ClientKind::kController).stop();
}

}  // namespace
}  // namespace vepro::net
