// Debug Adapter Protocol framing: "Content-Length: N\r\n\r\n" then N bytes of JSON, bounded in size.
#pragma once

#include <cstddef>
#include <istream>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>

namespace vepro::debugger::dap {

inline constexpr size_t kMaxFrameBytes = 16u << 20;  // far beyond any request a client sends
inline constexpr size_t kMaxHeaderBytes = 4096;

// A frame that cannot be read: the stream cannot be resynchronised after it, so the server stops.
class FrameError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The next frame's body; nothing at the end of the stream between frames. Throws FrameError for a header
// without a valid Content-Length, an oversized header or body, or a stream that ends inside a frame.
std::optional<std::string> read_frame(std::istream& in, size_t max_bytes = kMaxFrameBytes);

void write_frame(std::ostream& out, const std::string& body);

}  // namespace vepro::debugger::dap
