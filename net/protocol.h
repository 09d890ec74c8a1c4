// The frames of the VEPRO network protocol: header, payload, CRC-32 trailer, and a byte-stream decoder (docs/reference/protocol.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace vepro::net {

inline constexpr uint32_t kMagic = 0x4E525056;  // the bytes "VPRN" in little-endian order
inline constexpr uint8_t kVersion = 2;  // 2: welcome, heartbeat, server instance, client kinds and roles
inline constexpr size_t kHeaderSize = 16;
inline constexpr size_t kTrailerSize = 4;
inline constexpr uint32_t kMaxPayload = 1u << 20;  // the protocol's ceiling; a receiver may set a lower limit

enum class MessageType : uint8_t {
  kHello = 1,        // client: authentication token
  kOk = 2,           // server: the request of the given type succeeded
  kError = 3,        // server: error code and message
  kUpload = 4,       // client: one chunk of the program image
  kRun = 5,          // client: run the uploaded image
  kSubscribe = 6,    // client: stream a run's setpoints from a sequence number
  kStreamStart = 7,  // server: a subscribed run begins (run id, axes)
  kSetpoints = 8,    // server: consecutive setpoints with the sequence number of the first
  kRunEnd = 9,       // server: the subscribed run is over, how, and how many setpoints it had
  kFeed = 10,        // client: feed override in per-mille of f_max, signed
  kStatusQuery = 11, // client: ask for the status
  kStatus = 12,      // server: state, run, position, sample index, feed
  kBye = 13,         // either side: the connection ends
  kFeedSet = 14,     // server: the answer to feed, with the sequence number from which the new feed applies
  kStop = 15,        // client: end the run in progress (or the one being computed) where it is
  kWelcome = 16,     // server: the answer to hello: server instance, the connection's role, heartbeat interval
  kHeartbeat = 17,   // either side: nothing to say, still alive
};
inline constexpr uint8_t kLastMessageType = 17;

// A frame that breaks the protocol; the connection cannot continue after it.
struct ProtocolError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Frame {
  MessageType type{};
  uint32_t sequence = 0;
  std::vector<std::byte> payload;
};

// Header (magic, version, type, reserved 0, sequence, payload length), payload, CRC-32 of header and payload.
std::vector<std::byte> encode_frame(MessageType type, uint32_t sequence, std::span<const std::byte> payload);

// Reassembles frames from a byte stream however it is split. Each frame's sequence number must be one more
// than the previous one's (the first is 0), so a lost or repeated frame is detected. A length above
// `max_payload` is refused as soon as the header is in, before any of the payload is buffered.
class FrameDecoder {
 public:
  explicit FrameDecoder(uint32_t max_payload = kMaxPayload) : max_payload_(max_payload) {}
  // Frames whose header is not yet in are checked against the new limit (the server raises it after hello).
  void set_max_payload(uint32_t max_payload) { max_payload_ = max_payload; }
  void push(std::span<const std::byte> bytes);
  // The next complete frame, if one is buffered. Throws ProtocolError naming the bad field.
  std::optional<Frame> next();
  // Bytes received so far, for error messages ("at byte N").
  uint64_t offset() const { return consumed_; }

 private:
  uint32_t max_payload_;
  std::vector<std::byte> buffer_;
  uint64_t consumed_ = 0;
  uint32_t expected_sequence_ = 0;
};

std::string to_string(MessageType type);

// `text` with every control character (bytes below 0x20 and 0x7F) and backslash written as \xNN, so that text
// from a client or an uploaded image cannot forge or break a log line or terminal output.
std::string escape_controls(const std::string& text);

}  // namespace vepro::net
