// `vepro dap`'s transport: frames in from a stream (a reader thread, so that pause reaches a running program),
// requests handled in order on the calling thread, responses and events framed out.
#pragma once

#include <istream>
#include <ostream>

namespace vepro::debugger::dap {

// Serves one client until it disconnects or the input ends. Returns 0, or 1 after a frame that cannot be read
// (reported on `log`; the stream cannot be resynchronised). After a disconnect the reader thread is joined, which
// waits for the input to end; `detach` leaves it blocked instead (then `in` must live until the process exits).
// `in` must not be tied to `out` (std::cin is to std::cout: untie it), as they are used from two threads.
int serve(std::istream& in, std::ostream& out, std::ostream& log, bool detach = false);

}  // namespace vepro::debugger::dap
