// `vepro dap`'s transport: frames in from a stream (a reader thread), requests handled in order on the calling
// thread (a run command goes on on the adapter's worker thread), responses and events framed out.
#pragma once

#include <atomic>
#include <istream>
#include <memory>
#include <ostream>
#include <string>

#include "debugger/dap/adapter.h"

namespace vepro::debugger::dap {

// Far beyond any request (setBreakpoints nests 4 deep); a deeper message is refused before it is copied, as
// copying and printing JSON recurse once per level.
inline constexpr int kMaxNesting = 64;

// One client's side of the server, without the reader: frame bodies in, in order; responses and events numbered
// and framed out. serve() drives it from its queue; the fuzz target drives it straight from read_frame.
class Connection {
 public:
  Connection(std::ostream& out, std::ostream& log);
  // Handles one frame's body (one that is not JSON or nests deeper than kMaxNesting gets an error response
  // naming no request, and a line on `log`); false once the client has disconnected.
  bool handle(const std::string& body);
  // The client has gone (its input ended): a running command stops and its thread is joined.
  void close() { adapter_.halt(); }

 private:

  std::ostream& log_;
  int seq_ = 0;  // the adapter sends under its own lock
  Adapter adapter_;
};

// Serves one client until it disconnects or the input ends (a running command is stopped then). Returns 0, or 1 after a frame that cannot be read
// (reported on `log` as "vepro dap: error: malformed frame: WHY"; the stream cannot be resynchronised). After a
// disconnect the reader thread is joined, which waits for the input to end; `detach` leaves it blocked instead
// (then `in` must live until the process exits). `in` must not be tied to `out` (std::cin is to std::cout: untie
// it), as they are used from two threads.
int serve(std::istream& in, std::ostream& out, std::ostream& log, bool detach = false);

}  // namespace vepro::debugger::dap
