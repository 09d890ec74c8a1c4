// Reading and writing Content-Length frames, refusing anything malformed before it costs memory or time.
#include "debugger/dap/framing.h"

#include <charconv>

namespace vepro::debugger::dap {

namespace {

// One header line without its "\r\n"; nothing at a clean end of stream (no byte read).
std::optional<std::string> header_line(std::istream& in, size_t& header_bytes) {
  std::string line;
  for (int c; (c = in.get()) != std::char_traits<char>::eof();) {
    if (++header_bytes > kMaxHeaderBytes) throw FrameError("a frame header longer than " + std::to_string(kMaxHeaderBytes) + " bytes");
    if (c == '\n') {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      return line;
    }
    line.push_back(static_cast<char>(c));
  }
  if (line.empty() && header_bytes == 0) return std::nullopt;
  throw FrameError("the stream ended inside a frame header");
}

}  // namespace

std::optional<std::string> read_frame(std::istream& in, size_t max_bytes) {
  size_t header_bytes = 0;
  std::optional<size_t> length;
  for (;;) {
    std::optional<std::string> line = header_line(in, header_bytes);
    if (!line) return std::nullopt;
    if (line->empty()) break;
    size_t colon = line->find(':');
    if (colon == std::string::npos) throw FrameError("a frame header line without ':': '" + line->substr(0, 80) + "'");
    std::string name = line->substr(0, colon), value = line->substr(colon + 1);
    while (!value.empty() && value.front() == ' ') value.erase(0, 1);
    while (!value.empty() && value.back() == ' ') value.pop_back();
    if (name != "Content-Length") continue;  // Content-Type and the like carry nothing we need
    size_t n = 0;
    auto [end, error] = std::from_chars(value.data(), value.data() + value.size(), n);
    if (error == std::errc::result_out_of_range || (error == std::errc{} && n > max_bytes))
      throw FrameError("Content-Length " + value.substr(0, 40) + " exceeds the limit of " + std::to_string(max_bytes) + " bytes");
    if (error != std::errc{} || end != value.data() + value.size() || value.empty())
      throw FrameError("Content-Length '" + value.substr(0, 40) + "' is not a number");
    length = n;
  }
  if (!length) throw FrameError("a frame header without Content-Length");
  std::string body(*length, '\0');
  in.read(body.data(), static_cast<std::streamsize>(*length));
  if (static_cast<size_t>(in.gcount()) != *length)
    throw FrameError("the stream ended inside a frame body (" + std::to_string(in.gcount()) + " of " +
                     std::to_string(*length) + " bytes)");
  return body;
}

void write_frame(std::ostream& out, const std::string& body) {
  out << "Content-Length: " << body.size() << "\r\n\r\n" << body;
  out.flush();
}

}  // namespace vepro::debugger::dap
