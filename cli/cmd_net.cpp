// The clients of `vepro serve`: upload (and run), watch (setpoints to CSV), feed (override), status and stop.
#include "command.h"

#include "net/client.h"
#include "net/stream.h"
#include "peripherals/curve.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace vepro::cli {
namespace {

struct Connection {
  std::string address;
  std::string token;
};

void add_connection(CLI::App* sub, Connection& c) {
  sub->add_option("address", c.address, "HOST:PORT of the server")->required();
  sub->add_option("--token", c.token, "token the server asks for")->envname("VEPRO_TOKEN");
}

// Runs a client action; connection, protocol and server errors become `vepro <cmd>: error: <where>: <why>`.
template <class Action>
int with_client(const char* command, const std::string& where, Action action) {
  try {
    return action();
  } catch (const net::ClientError& e) {
    std::cerr << "vepro " << command << ": error: " << where << ": " << e.what() << '\n';
    return kExitInputError;
  } catch (const std::exception& e) {
    std::cerr << "vepro " << command << ": error: " << where << ": " << e.what() << '\n';
    return kExitInternal;
  }
}

std::string feed_text(int32_t permille) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(3) << permille / double(net::kFeedMax);
  return out.str();
}

struct UploadOptions {
  Connection server;
  std::string program;
  bool no_run = false;
};

int upload(const UploadOptions& o) {
  std::ifstream in(o.program, std::ios::binary);
  if (!in) {
    std::cerr << "vepro upload: error: " << o.program << ": cannot open the file\n";
    return kExitInputError;
  }
  const std::vector<char> raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) {
    std::cerr << "vepro upload: error: " << o.program << ": cannot read the file\n";
    return kExitInputError;
  }
  return with_client("upload", o.server.address, [&] {
    net::Client client(o.server.address, o.server.token);
    try {
      client.upload(std::as_bytes(std::span(raw.data(), raw.size())));
    } catch (const net::ServerError& e) {
      // The server names where the image is bad; the file is what the user knows it by.
      std::cerr << "vepro upload: error: " << o.program << ": " << e.what() << '\n';
      return int(kExitInputError);
    }
    if (o.no_run) return int(kExitOk);
    try {
      client.run();
    } catch (const net::ServerError& e) {
      std::cerr << "vepro upload: error: " << o.program << ": " << e.what() << '\n';
      return int(e.code == net::ErrorCode::kRunFailed ? kExitFault : kExitInputError);
    }
    std::cout << "run " << client.status().run << " started\n";
    client.bye();
    return int(kExitOk);
  });
}

struct WatchOptions {
  Connection server;
  std::string output;
  uint32_t run = 0;
  uint64_t from = 0;
};

int watch(const WatchOptions& o) {
  if (o.from > 0 && o.run == 0) {
    std::cerr << "vepro watch: error: --from needs --run (the run the sequence number belongs to)\n";
    return kExitUsage;
  }
  std::ofstream file;
  if (!o.output.empty()) {
    // Resuming appends to the CSV written so far.
    file.open(o.output, o.from > 0 ? std::ios::app : std::ios::trunc);
    if (!file) {
      std::cerr << "vepro watch: error: " << o.output << ": cannot write the file\n";
      return kExitInputError;
    }
  }
  std::ostream& out = o.output.empty() ? std::cout : file;
  uint32_t run = o.run;
  uint64_t next = o.from;
  return with_client("watch", o.server.address, [&] {
    net::Client client(o.server.address, o.server.token);
    client.subscribe(o.run, o.from);
    try {
      while (true) {
        auto event = client.next_event();
        if (auto* start = std::get_if<net::StreamStart>(&event)) {
          run = start->run;
          if (o.from == 0) net::write_csv_header(out, start->axes);
        } else if (auto* batch = std::get_if<net::Setpoints>(&event)) {
          if (batch->first != next) {
            throw net::ClientError("setpoint " + std::to_string(batch->first) + " arrived where " + std::to_string(next) +
                                   " was due");
          }
          net::write_csv_rows(out, batch->first, batch->values, batch->width);
          next += batch->rows();
        } else {
          const auto& end = std::get<net::RunEnd>(event);
          out.flush();
          if (!out) throw std::runtime_error("cannot write the CSV");
          if (end.outcome != net::RunOutcome::kCompleted) {
            std::cerr << "vepro watch: error: " << o.server.address << ": run " << end.run << " " << to_string(end.outcome)
                      << ": " << end.message << '\n';
            return int(kExitFault);
          }
          client.bye();
          return int(kExitOk);
        }
      }
    } catch (const net::ClientError&) {
      out.flush();
      std::cerr << "vepro watch: note: " << next << " setpoints of run " << run << " were written; resume with --run " << run
                << " --from " << next << '\n';
      throw;
    }
  });
}

struct FeedOptions {
  Connection server;
  double feed = 1;
};

int feed(const FeedOptions& o) {
  const double permille = o.feed * net::kFeedMax;
  if (std::abs(permille - std::round(permille)) > 1e-6) {
    std::cerr << "vepro feed: error: " << o.feed << ": the feed is set in steps of 0.001 of f_max\n";
    return kExitUsage;
  }
  return with_client("feed", o.server.address, [&] {
    net::Client client(o.server.address, o.server.token);
    const net::FeedSet set = client.feed(static_cast<int32_t>(std::lround(permille)));
    // Where it took effect makes a mid-run change reproducible (docs/protocol.md).
    std::cout << "feed " << feed_text(set.permille);
    if (set.run != 0) std::cout << " from setpoint " << set.from << " of run " << set.run;
    std::cout << '\n';
    client.bye();
    return int(kExitOk);
  });
}

int status(const Connection& o) {
  return with_client("status", o.address, [&] {
    net::Client client(o.address, o.token);
    const net::Status s = client.status();
    std::cout << "state " << to_string(s.state) << "\nrun " << s.run << "\nemitted " << s.emitted << "\nsample " << s.sample
              << "\nfeed " << feed_text(s.feed) << "\nposition";
    for (size_t a = 0; a < s.position.size(); ++a) std::cout << ' ' << periph::axis_name(static_cast<int>(a) + 1) << '=' << s.position[a];
    std::cout << '\n';
    client.bye();
    return int(kExitOk);
  });
}

int stop(const Connection& o) {
  return with_client("stop", o.address, [&] {
    net::Client client(o.address, o.token);
    client.stop();
    std::cout << "stop requested: watchers get the run's end (outcome stopped) after the setpoints produced so far\n";
    client.bye();
    return int(kExitOk);
  });
}

RegisterCommand reg_upload{61, [](CLI::App& app, int& rc) {
  static UploadOptions options;
  auto* sub = app.add_subcommand("upload", "Upload a .vbin program to `vepro serve` and run it");
  add_connection(sub, options.server);
  sub->add_option("program", options.program, "object file (.vbin)")->required();
  sub->add_flag("--no-run", options.no_run, "upload only; start it later with another upload");
  sub->callback([&rc] { rc = upload(options); });
}};

RegisterCommand reg_watch{62, [](CLI::App& app, int& rc) {
  static WatchOptions options;
  auto* sub = app.add_subcommand("watch", "Write the setpoints a `vepro serve` run streams as CSV, until the run ends");
  add_connection(sub, options.server);
  sub->add_option("-o,--output", options.output, "CSV file (default: standard output)");
  sub->add_option("--run", options.run, "run to watch (default: the one in progress, or else the next)");
  sub->add_option("--from", options.from, "resume at this sequence number (appends to the CSV)");
  sub->callback([&rc] { rc = watch(options); });
}};

RegisterCommand reg_feed{63, [](CLI::App& app, int& rc) {
  static FeedOptions options;
  auto* sub = app.add_subcommand("feed", "Set the feed override of `vepro serve`: F of f_max, negative reverses");
  add_connection(sub, options.server);
  sub->add_option("F", options.feed, "fraction of f_max, -1..1")->required()->check(CLI::Range(-1.0, 1.0));
  sub->callback([&rc] { rc = feed(options); });
}};

RegisterCommand reg_status{64, [](CLI::App& app, int& rc) {
  static Connection options;
  auto* sub = app.add_subcommand("status", "Show the state, run, sample index, feed and position of `vepro serve`");
  add_connection(sub, options);
  sub->callback([&rc] { rc = status(options); });
}};

RegisterCommand reg_stop{65, [](CLI::App& app, int& rc) {
  static Connection options;
  auto* sub = app.add_subcommand("stop", "End the run `vepro serve` is streaming (or computing) where it is");
  add_connection(sub, options);
  sub->callback([&rc] { rc = stop(options); });
}};

}  // namespace
}  // namespace vepro::cli
