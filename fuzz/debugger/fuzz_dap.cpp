// Fuzzes vepro dap's framing and request dispatch: any byte stream a client could send gives responses, events
// or the malformed-frame error, never a crash, a sanitizer report, a hang or unbounded memory.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <streambuf>
#include <string>

#include "debugger/dap/framing.h"
#include "debugger/dap/server.h"

namespace {

using nlohmann::json;
namespace dap = vepro::debugger::dap;

constexpr size_t kMaxInput = 16384;
constexpr int kMaxFrames = 48;
constexpr int kMaxSteps = 5000;  // the programs end in about 200 steps; forever.vasm ends at this limit

// Swallows the server's output: a response may be megabytes (readMemory, disassemble) and is not kept.
struct Discard : std::streambuf {
  int overflow(int c) override { return c; }
  std::streamsize xsputn(const char*, std::streamsize n) override { return n; }
};

// A program name the input gives is replaced by one of the debugger tests' programs (by file name; calls.vasm
// otherwise), so that launch reads no other file.
std::string program(const std::string& named) {
  static const std::string dir = VEPRO_FUZZ_PROGRAMS;
  std::string file = std::filesystem::path(named).filename().string();
  if (file != "fault.vasm" && file != "forever.vasm") file = "calls.vasm";
  return dir + "/" + file;
}

enum class Frame { kAsIs, kChanged, kSkipped };

// The requests whose arguments would reach outside the process, made harmless.
Frame contain(json& m) {
  if (!m.is_object() || !m.contains("command") || !m["command"].is_string() || !m.contains("arguments") ||
      !m["arguments"].is_object())
    return Frame::kAsIs;
  json& a = m["arguments"];
  const std::string command = m["command"];
  if (command == "launch") {
    a["program"] = program(a.contains("program") && a["program"].is_string() ? a["program"].get<std::string>() : "");
    if (!a.contains("maxSteps") || a["maxSteps"].is_null() || (a["maxSteps"].is_number_integer() && a["maxSteps"].get<int64_t>() > kMaxSteps))
      a["maxSteps"] = kMaxSteps;
    return Frame::kChanged;
  }
  if (command == "setBreakpoints" && a.contains("source") && a["source"].is_object() && a["source"].contains("path") &&
      a["source"]["path"].is_string()) {
    a["source"]["path"] = program(a["source"]["path"]);
    return Frame::kChanged;
  }
  if (command == "evaluate" && a.contains("expression") && a["expression"].is_string()) {
    // `trace on FILE` and `save breakpoints FILE` write where the input says, `source FILE` reads any file.
    std::istringstream words(a["expression"].get<std::string>());
    std::string first;
    words >> first;
    if (first == "trace" || first == "save" || first == "source") return Frame::kSkipped;
  }
  return Frame::kAsIs;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > kMaxInput) return 0;
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  Discard discard;
  std::ostream out(&discard), log(&discard);
  dap::Connection connection(out, log);
  try {
    int frames = 0;
    while (std::optional<std::string> body = dap::read_frame(in)) {
      if (++frames > kMaxFrames) break;
      // Bodies go to the server as they came unless they had to be changed (then dumped again).
      json m = json::parse(*body, nullptr, false);
      const Frame f = m.is_discarded() ? Frame::kAsIs : contain(m);
      if (f == Frame::kSkipped) continue;
      if (!connection.handle(f == Frame::kChanged ? m.dump() : *body)) break;
    }
  } catch (const dap::FrameError&) {
    // the documented end of a stream that cannot be resynchronised (serve() reports it and returns 1)
  }
  return 0;
}
