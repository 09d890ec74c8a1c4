// `vepro dap`: the Debug Adapter Protocol server for editors, on stdin/stdout or for one TCP client (--port).
#include "command.h"
#include "number_option.h"

#include <unistd.h>

#include <boost/asio.hpp>
#include <iostream>

#include "debugger/dap/server.h"

namespace vepro::cli {
namespace {

struct DapOptions {
  int port = -1;
};

// The reader thread may still wait on stdin after a disconnect; the process ends anyway.
int serve_stdio() {
  std::ios::sync_with_stdio(false);
  std::cin.tie(nullptr);  // a read must not flush std::cout: the reader thread reads, the main thread writes
  return debugger::dap::serve(std::cin, std::cout, std::cerr, true) == 0 ? kExitOk : kExitInputError;
}

int dap(const DapOptions& o) {
  if (o.port < 0) return serve_stdio();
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
  ip::tcp::socket client(io);
  acceptor.accept(client, ec);
  if (ec) {
    std::cerr << "vepro dap: error: accept: " << ec.message() << '\n';
    return kExitInputError;
  }
  // The connection becomes stdin and stdout: two streams with their own buffers, one per thread.
  if (dup2(client.native_handle(), STDIN_FILENO) < 0 || dup2(client.native_handle(), STDOUT_FILENO) < 0) {
    std::cerr << "vepro dap: error: cannot serve the connection on stdio\n";
    return kExitInternal;
  }
  return serve_stdio();
}

RegisterCommand reg{46, [](CLI::App& app, int& rc) {
  static DapOptions options;
  static const std::string where = "dap";
  auto* sub = app.add_subcommand("dap", "Debug Adapter Protocol server for editors (VS Code, nvim-dap, dape) on stdio");
  add_number(*sub, "--port", options.port, "serve one TCP client on 127.0.0.1:PORT instead (0: any free port)", whole(0, 65535));
  sub->callback(guarded("dap", where, rc, [] { return dap(options); }));
}};

}  // namespace
}  // namespace vepro::cli
