// The clients of `vepro serve`: upload (and run), watch (setpoints to CSV), feed (override), status and stop.
#include "command.h"
#include "file_error.h"
#include "file_options.h"
#include "number_option.h"

#include "net/client.h"
#include "net/stream.h"
#include "peripherals/curve.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <unistd.h>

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
    // The server's messages may carry text from an uploaded image: control characters are escaped.
    std::cerr << "vepro " << command << ": error: " << where << ": " << net::escape_controls(e.what()) << '\n';
    return kExitInputError;
  } catch (const std::exception& e) {
    std::cerr << "vepro " << command << ": error: " << where << ": " << net::escape_controls(e.what()) << '\n';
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
  std::string why = unreadable_reason(o.program);
  std::ifstream in;
  if (why.empty()) in.open(o.program, std::ios::binary);
  if (why.empty() && !in) why = errno_text();
  if (!why.empty()) {
    std::cerr << "vepro upload: error: " << o.program << ": cannot open the file: " << why << '\n';
    return kExitInputError;
  }
  const std::vector<char> raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) {
    std::cerr << "vepro upload: error: " << o.program << ": cannot read the file: " << errno_text() << '\n';
    return kExitInputError;
  }
  return with_client("upload", o.server.address, [&] {
    net::Client client(o.server.address, o.server.token, net::ClientKind::kUploader);
    try {
      client.upload(std::as_bytes(std::span(raw.data(), raw.size())));
    } catch (const net::ServerError& e) {
      // The server names where the image is bad; the file is what the user knows it by.
      std::cerr << "vepro upload: error: " << o.program << ": " << net::escape_controls(e.what()) << '\n';
      return int(kExitInputError);
    }
    if (o.no_run) return int(kExitOk);
    try {
      client.run();  // waits as long as the server computes (it sends heartbeats meanwhile)
    } catch (const net::ServerError& e) {
      std::cerr << "vepro upload: error: " << o.program << ": " << net::escape_controls(e.what()) << '\n';
      return int(e.code == net::ErrorCode::kRunFailed ? kExitFault : kExitInputError);
    }
    std::cout << "run " << client.status().run << " started (server instance " << net::instance_text(client.instance())
              << ")\n";
    client.bye();
    return int(kExitOk);
  });
}

struct WatchOptions {
  Connection server;
  std::string output;
  uint32_t run = 0;
  std::string instance;  // 16 hex digits; needed to resume
  uint64_t from = 0;
  bool resume = false;
  bool live = false;
};

// Writes all of `data` to `fd` with as few write calls as the kernel allows: a batch of whole rows at a time,
// so a killed watch leaves at most the last batch's tail torn (which --resume trims).
void write_all(int fd, const std::string& data) {
  for (size_t at = 0; at < data.size();) {
    const ssize_t n = ::write(fd, data.data() + at, data.size() - at);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw std::runtime_error(std::string("cannot write the CSV: ") + std::strerror(errno));
    at += static_cast<size_t>(n);
  }
}

// A CSV being resumed: how many setpoints it holds, its header and its last row (after trimming a torn row).
struct ResumedFile {
  uint64_t rows = 0;
  std::string header, last_row;  // without the newline; last_row empty when there are no rows
  size_t trimmed = 0;            // bytes of a torn last row cut off
};

std::optional<ResumedFile> open_for_resume(const std::string& path, int fd, std::string& error) {
  std::string text;
  char buffer[1 << 16];
  for (ssize_t n; (n = ::read(fd, buffer, sizeof buffer)) != 0;) {
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return error = path + ": cannot read the file: " + std::strerror(errno), std::nullopt;
    text.append(buffer, static_cast<size_t>(n));
  }
  ResumedFile f;
  const size_t keep = text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1;
  f.trimmed = text.size() - keep;
  text.resize(keep);
  if (f.trimmed && ::ftruncate(fd, static_cast<off_t>(keep)) != 0) {
    return error = path + ": cannot trim the torn last row: " + std::strerror(errno), std::nullopt;
  }
  const size_t header_end = text.find('\n');
  if (header_end == std::string::npos || text.rfind("t,", 0) != 0) {
    return error = path + ":1: no setpoint CSV header to resume after", std::nullopt;
  }
  f.header = text.substr(0, header_end);
  if (keep > header_end + 1) {
    const size_t start = text.rfind('\n', keep - 2) + 1;
    f.last_row = text.substr(start, keep - 1 - start);
    const std::string t = f.last_row.substr(0, f.last_row.find(','));
    const auto lines = static_cast<uint64_t>(std::count(text.begin(), text.end(), '\n'));
    if (t.empty() || t.find_first_not_of("0123456789") != std::string::npos) {
      return error = path + ":" + std::to_string(lines) + ": the last row has no sequence number", std::nullopt;
    }
    f.rows = std::stoull(t) + 1;
  }
  return f;
}

std::string csv_rows(uint64_t first, std::span<const int64_t> values, size_t width) {
  std::ostringstream out;
  net::write_csv_rows(out, first, values, width);
  return out.str();
}

int watch(const WatchOptions& o) {
  const auto usage = [](const std::string& why) {
    std::cerr << "vepro watch: error: " << why << '\n';
    return int(kExitUsage);
  };
  uint64_t instance = 0;
  if (!o.instance.empty()) {
    if (o.instance.size() != 16 || o.instance.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos) {
      return usage("--instance " + o.instance + ": not the 16 hex digits `vepro serve` prints");
    }
    instance = std::stoull(o.instance, nullptr, 16);
  }
  const bool resuming = o.resume || o.from > 0;
  if (resuming && (o.run == 0 || instance == 0)) {
    return usage("resuming needs --run and --instance (the run the setpoints belong to, and the server that ran it)");
  }
  if (o.resume && o.output.empty()) return usage("--resume continues the CSV named by -o");
  if (o.live && resuming) return usage("--live joins at the newest setpoint; it does not resume");

  int fd = STDOUT_FILENO;
  std::optional<ResumedFile> resumed;
  if (!o.output.empty()) {
    fd = ::open(o.output.c_str(), resuming ? O_RDWR : O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) {
      std::cerr << "vepro watch: error: " << o.output << ": cannot " << (resuming ? "open" : "write") << " the file: "
                << std::strerror(errno) << '\n';
      return kExitInputError;
    }
    if (resuming) {
      std::string error;
      resumed = open_for_resume(o.output, fd, error);
      if (!resumed) {
        std::cerr << "vepro watch: error: " << error << '\n';
        return kExitInputError;
      }
      if (resumed->trimmed) std::cerr << "vepro watch: note: " << o.output << ": trimmed a torn last row of " << resumed->trimmed << " bytes\n";
      if (o.from > 0 && o.from != resumed->rows) {
        std::cerr << "vepro watch: error: " << o.output << ": the file holds " << resumed->rows << " setpoints, not --from "
                  << o.from << '\n';
        return kExitInputError;
      }
      ::lseek(fd, 0, SEEK_END);
    }
  }
  const uint64_t from = resumed ? resumed->rows : o.from;
  // A resume into a file asks for its last row again and checks it: only the run the file holds continues it.
  const bool overlap = resumed && from > 0;
  uint32_t run = o.run;
  uint64_t next = from;
  uint64_t server_instance = instance;
  bool started = false;  // the stream began: the file has (or may have) rows of this run
  const int rc = with_client("watch", o.server.address, [&] {
    net::Client client(o.server.address, o.server.token, net::ClientKind::kWatcher);
    client.interrupt_on_signals();
    server_instance = client.instance();
    try {
      client.subscribe(o.run, overlap ? from - 1 : from, instance, o.live);
      while (true) {
        auto event = client.next_event();
        if (auto* start = std::get_if<net::StreamStart>(&event)) {
          run = start->run;
          started = true;
          next = start->first + (overlap ? 1 : 0);
          std::ostringstream header;
          net::write_csv_header(header, start->axes);
          if (resumed && header.str() != resumed->header + "\n") {
            throw net::ClientError("run " + std::to_string(run) + " has " + std::to_string(start->axes) +
                                   " axes, unlike the header of " + o.output);
          }
          if (!resumed) write_all(fd, header.str());
        } else if (auto* batch = std::get_if<net::Setpoints>(&event)) {
          std::span<const int64_t> values = batch->values;
          uint64_t first = batch->first;
          if (overlap && first + 1 == next && !values.empty()) {
            const std::string row = csv_rows(first, values.first(batch->width), batch->width);
            if (row != resumed->last_row + "\n") {
              throw net::ClientError("setpoint " + std::to_string(first) + " of run " + std::to_string(run) +
                                     " differs from the last row of " + o.output + ": the file holds another run");
            }
            values = values.subspan(batch->width);
            ++first;
          }
          if (first != next) {
            throw net::ClientError("setpoint " + std::to_string(first) + " arrived where " + std::to_string(next) + " was due");
          }
          write_all(fd, csv_rows(first, values, batch->width));
          next += values.size() / batch->width;
        } else {
          const auto& end = std::get<net::RunEnd>(event);
          if (end.outcome != net::RunOutcome::kCompleted) {
            std::cerr << "vepro watch: error: " << o.server.address << ": run " << end.run << " " << to_string(end.outcome)
                      << ": " << net::escape_controls(end.message) << '\n';
            return int(kExitFault);
          }
          client.bye();
          return int(kExitOk);
        }
      }
    } catch (const net::ClientError& e) {
      const auto* interrupted = dynamic_cast<const net::Interrupted*>(&e);
      if (interrupted) std::cerr << "vepro watch: " << e.what() << '\n';
      else std::cerr << "vepro watch: error: " << o.server.address << ": " << net::escape_controls(e.what()) << '\n';
      if (started) {
        std::cerr << "vepro watch: note: " << next << " setpoints of run " << run << " (server instance "
                  << net::instance_text(server_instance) << ") were written; resume with --run " << run << " --instance "
                  << net::instance_text(server_instance)
                  << (o.output.empty() ? " --from " + std::to_string(next) : " --resume -o " + o.output) << '\n';
      }
      return interrupted ? 128 + interrupted->signal : int(kExitInputError);
    }
  });
  if (fd != STDOUT_FILENO) ::close(fd);
  return rc;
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
    net::Client client(o.server.address, o.server.token, net::ClientKind::kController);
    const net::FeedSet set = client.feed(static_cast<int32_t>(std::lround(permille)));
    // Where it took effect makes a mid-run change reproducible (docs/reference/protocol.md).
    std::cout << "feed " << feed_text(set.permille);
    if (set.run != 0) std::cout << " from setpoint " << set.from << " of run " << set.run;
    std::cout << '\n';
    client.bye();
    return int(kExitOk);
  });
}

int status(const Connection& o) {
  return with_client("status", o.address, [&] {
    net::Client client(o.address, o.token, net::ClientKind::kController);
    const net::Status s = client.status();
    std::cout << "state " << to_string(s.state) << "\ninstance " << net::instance_text(s.instance) << "\nrun " << s.run << "\nemitted " << s.emitted << "\nsample " << s.sample
              << "\nfeed " << feed_text(s.feed) << "\nposition";
    for (size_t a = 0; a < s.position.size(); ++a) std::cout << ' ' << periph::axis_name(static_cast<int>(a) + 1) << '=' << s.position[a];
    std::cout << '\n';
    client.bye();
    return int(kExitOk);
  });
}

int stop(const Connection& o) {
  return with_client("stop", o.address, [&] {
    net::Client client(o.address, o.token, net::ClientKind::kController);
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
  add_input(*sub, "program", options.program, "object file (.vbin)")->required();
  sub->add_flag("--no-run", options.no_run, "upload only; start it later with another upload");
  sub->callback([&rc] { rc = upload(options); });
}};

RegisterCommand reg_watch{62, [](CLI::App& app, int& rc) {
  static WatchOptions options;
  auto* sub = app.add_subcommand("watch", "Write the setpoints a `vepro serve` run streams as CSV, until the run ends");
  add_connection(sub, options.server);
  add_output(*sub, "-o,--output", options.output, "CSV file (default: standard output)");
  add_number(*sub, "--run", options.run, "run to watch (default: the one in progress, or else the next)", whole(1, UINT32_MAX));
  sub->add_option("--instance", options.instance, "the server instance the run belongs to (needed to resume)");
  add_number(*sub, "--from", options.from, "resume at this sequence number (with -o: the file must hold exactly that many)",
             whole(0, INT64_MAX));
  sub->add_flag("--resume", options.resume, "continue the CSV given by -o: trims a torn last row, checks its last row");
  sub->add_flag("--live", options.live, "join the run in progress at its newest setpoint");
  sub->callback([&rc] { rc = watch(options); });
}};

RegisterCommand reg_feed{63, [](CLI::App& app, int& rc) {
  static FeedOptions options;
  auto* sub = app.add_subcommand("feed", "Set the feed override of `vepro serve`: F of f_max, negative reverses");
  add_connection(sub, options.server);
  add_number(*sub, "F", options.feed, "the feed override: a fraction of f_max (0: hold)", real(-1, 1, "of f_max"))->required();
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
