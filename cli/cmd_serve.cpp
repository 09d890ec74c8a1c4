// `vepro serve`: the VEPRO hardware on the network; uploaded .vbin programs run on the VM, their setpoints stream out.
#include "command.h"

#include "net/server.h"
#include "object/vbin.h"
#include "peripherals/setpoint.h"
#include "vm/machine.h"

#include <boost/asio/signal_set.hpp>

#include <csignal>
#include <iostream>
#include <memory>

namespace vepro::cli {
namespace {

struct ServeOptions {
  ServeOptions() { server.listen = "127.0.0.1:7878"; }
  net::ServerOptions server;
  double idle_seconds = 30;
  uint64_t max_steps = 1'000'000'000;  // as `vepro run`: an uploaded endless loop must not hold the worker forever
  uint64_t max_setpoints = 50'000'000;
};

// Collects the VM's setpoints as the rows the server streams: t (the setpoint index), axes, plc, flags, event.
class TableSink : public periph::SetpointSink {
 public:
  TableSink(int axes, uint64_t limit) : limit_(limit) { table.axes = axes; }
  void write(const periph::SetpointBlock& block) override {
    if (table.rows() + block.size() > limit_) {
      throw std::length_error("the program emits more than " + std::to_string(limit_) + " setpoints (--max-setpoints)");
    }
    for (size_t i = 0; i < block.size(); ++i) {
      table.values.push_back(static_cast<int64_t>(table.rows()));
      for (int32_t v : block.row(i)) table.values.push_back(v);
      table.values.push_back(block.plc[i]);
      table.values.push_back((block.rapid(i) ? net::kRapidFlag : 0) | (block.flags[i] & periph::kEvent ? net::kEventFlag : 0));
      table.values.push_back(block.event[i]);
    }
  }
  net::SetpointTable table;

 private:
  uint64_t limit_;
};

// The VM as the server's Runner: the upload is checked as a .vbin object file, a run executes it to END.
class VmRunner : public net::Runner {
 public:
  VmRunner(uint64_t max_steps, uint64_t max_setpoints) : max_steps_(max_steps), max_setpoints_(max_setpoints) {}

  std::optional<std::string> check(std::span<const std::byte> image) override {
    auto program = object::read(image);
    if (!program) return program.error().message();
    return std::nullopt;
  }

  Expected<net::SetpointTable, std::string> run(std::span<const std::byte> image) override {
    auto program = object::read(image);
    if (!program) return unexpected(program.error().message());
    TableSink sink(static_cast<int>(program->config.dim), max_setpoints_);
    vm::MachineOptions options;
    options.max_steps = max_steps_;
    vm::Machine machine(std::move(*program), sink, options);
    const vm::RunResult result = machine.run();
    if (result.fault) return unexpected(result.fault->message());
    return std::move(sink.table);
  }

 private:
  uint64_t max_steps_, max_setpoints_;
};

int serve(ServeOptions& o) {
  o.server.idle_timeout = std::chrono::milliseconds(static_cast<int64_t>(o.idle_seconds * 1000));
  o.server.log = [](const std::string& line) { std::cerr << "vepro serve: " << line << '\n'; };
  VmRunner runner(o.max_steps, o.max_setpoints);
  std::unique_ptr<net::Server> server;
  try {
    server = std::make_unique<net::Server>(o.server, runner);
  } catch (const std::invalid_argument& e) {
    std::cerr << "vepro serve: error: " << o.server.listen << ": " << e.what() << '\n';
    return kExitUsage;
  } catch (const boost::system::system_error& e) {
    std::cerr << "vepro serve: error: " << o.server.listen << ": cannot listen: " << e.code().message() << '\n';
    return kExitInputError;
  }
  boost::asio::signal_set signals(server->io(), SIGINT, SIGTERM);
  signals.async_wait([&](const boost::system::error_code& ec, int) {
    if (!ec) server->stop();
  });
  std::cerr << "vepro serve: listening on port " << server->port() << " at " << o.server.servo_hz << " Hz\n";
  server->run();
  return kExitOk;
}

RegisterCommand reg{60, [](CLI::App& app, int& rc) {
  static ServeOptions options;
  auto* sub = app.add_subcommand("serve", "Serve the VM on the network: upload, run, stream setpoints, feed override, status, stop");
  sub->add_option("--listen", options.server.listen, "IP:PORT to listen on (a non-loopback address needs --token)")
      ->capture_default_str();
  sub->add_option("--token", options.server.token, "token clients must present")->envname("VEPRO_TOKEN");
  sub->add_option("--servo-hz", options.server.servo_hz, "setpoints per second; 0 streams unpaced")->capture_default_str();
  sub->add_option("--max-clients", options.server.max_clients, "connections served at once")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--max-image", options.server.max_image, "largest program upload in bytes")->capture_default_str();
  sub->add_option("--idle-timeout", options.idle_seconds, "seconds without traffic before a client is dropped")
      ->capture_default_str()->check(CLI::Range(0.001, 86400.0));
  sub->add_option("--history", options.server.history, "setpoints kept per run for slow and resuming watchers")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--max-steps", options.max_steps, "instructions per kernel before a run is stopped (0: no limit)")
      ->capture_default_str();
  sub->add_option("--max-setpoints", options.max_setpoints, "setpoints a run may emit")->capture_default_str();
  sub->callback(guarded("serve", options.server.listen, rc, [] { return serve(options); }));
}};

}  // namespace
}  // namespace vepro::cli
