// `vepro dap`: the Debug Adapter Protocol server for editors, on stdin/stdout or for one TCP client (--port).
#include "command.h"

#include <boost/asio.hpp>
#include <iostream>

#include "debugger/dap/server.h"

namespace vepro::cli {
namespace {

struct DapOptions {
  int port = -1;
};

int dap(const DapOptions& o) {
  if (o.port < 0) {
    std::ios::sync_with_stdio(false);
    // The reader may still wait on stdin after a disconnect; the process ends anyway.
    return debugger::dap::serve(std::cin, std::cout, std::cerr, true) == 0 ? kExitOk : kExitInputError;
  }
  namespace ip = boost::asio::ip;
  boost::asio::io_context io;
  boost::system::error_code ec;
  ip::tcp::acceptor acceptor(io);
  ip::tcp::endpoint endpoint(ip::make_address("127.0.0.1"), static_cast<unsigned short>(o.port));
  acceptor.open(endpoint.protocol(), ec);
  if (!ec) acceptor.set_option(ip::tcp::acceptor::reuse_address(true), ec);
  if (!ec) acceptor.bind(endpoint, ec);
  if (!ec) acceptor.listen(1, ec);
  if (ec) {
    std::cerr << "vepro dap: error: cannot listen on 127.0.0.1:" << o.port << ": " << ec.message() << '\n';
    return kExitUsage;
  }
  std::cerr << "vepro dap: listening on 127.0.0.1:" << acceptor.local_endpoint().port() << '\n';
  static ip::tcp::iostream client;  // outlives a reader thread left waiting after the disconnect
  acceptor.accept(client.socket(), ec);
  if (ec) {
    std::cerr << "vepro dap: error: accept: " << ec.message() << '\n';
    return kExitInputError;
  }
  return debugger::dap::serve(client, client, std::cerr, true) == 0 ? kExitOk : kExitInputError;
}

RegisterCommand reg{46, [](CLI::App& app, int& rc) {
  static DapOptions options;
  static const std::string where = "dap";
  auto* sub = app.add_subcommand("dap", "Debug Adapter Protocol server for editors (VS Code, nvim-dap, dape) on stdio");
  sub->add_option("--port", options.port, "serve one TCP client on 127.0.0.1:PORT instead (0: any free port)")
      ->check(CLI::Range(0, 65535));
  sub->callback(guarded("dap", where, rc, [] { return dap(options); }));
}};

}  // namespace
}  // namespace vepro::cli
