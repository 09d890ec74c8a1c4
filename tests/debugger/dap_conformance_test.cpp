// vepro dap against the Debug Adapter Protocol's argument rules: every request it answers, sent without the
// arguments the specification requires, with each of them missing or of the wrong type, and with extra ones;
// and the launch arguments' own checks (issue 28).
#include <gtest/gtest.h>

#include "dap_client.h"
#include "programs.h"

using namespace vepro::debugger::testing;

namespace {

const std::string kForever = kPrograms + "/forever.vasm";

// The specification's required arguments of each request vepro dap answers, and a valid value of each (for
// the program stopped on entry at kForever's first instruction).
struct Request {
  std::string command;
  json valid;  // every required argument with a value of its type
};
const std::vector<Request>& requests_with_required_arguments() {
  static const std::vector<Request> list{
      {"setBreakpoints", {{"source", {{"path", kForever}}}}},
      {"setFunctionBreakpoints", {{"breakpoints", json::array()}}},
      {"setExceptionBreakpoints", {{"filters", json::array()}}},
      {"dataBreakpointInfo", {{"name", "R(4)"}}},
      {"setDataBreakpoints", {{"breakpoints", json::array()}}},
      {"stackTrace", {{"threadId", 0}}},
      {"scopes", {{"frameId", 0}}},
      {"variables", {{"variablesReference", 1}}},
      {"setVariable", {{"variablesReference", 1}, {"name", "R(4)"}, {"value", "1"}}},
      {"evaluate", {{"expression", "R(4)"}}},
      {"continue", {{"threadId", 0}}},
      {"next", {{"threadId", 0}}},
      {"stepIn", {{"threadId", 0}}},
      {"stepOut", {{"threadId", 0}}},
      {"stepBack", {{"threadId", 0}}},
      {"reverseContinue", {{"threadId", 0}}},
      {"pause", {{"threadId", 0}}},
      {"disassemble", {{"memoryReference", "0x0"}, {"instructionCount", 1}}},
      {"readMemory", {{"memoryReference", "0x0"}, {"count", 4}}},
  };
  return list;
}

// A value of another JSON type than `v`'s.
json wrong_type(const json& v) {
  if (v.is_number()) return "0";
  if (v.is_string()) return 5;
  if (v.is_array()) return json::object();
  return "x";
}

// Launched and stopped on entry.
void launch(DapClient& c, json arguments = json::object()) {
  ASSERT_TRUE(c.request("initialize", {{"adapterID", "vepro"}})["success"]);
  arguments["program"] = kForever;
  arguments["stopOnEntry"] = true;
  const json launched = c.request("launch", arguments);
  ASSERT_TRUE(launched["success"]) << launched;
  const size_t from = c.seen();
  c.request("configurationDone");
  ASSERT_EQ(c.message(c.await(run_ended, from))["body"]["reason"], "entry");
}

void expect_refused(DapClient& c, const std::string& command, json arguments, const std::string& message) {
  const json r = c.request(command, arguments);
  EXPECT_FALSE(r["success"]) << command << " " << arguments.dump();
  EXPECT_EQ(r["message"], message) << command << " " << arguments.dump();
}

}  // namespace

TEST(DapConformance, RefusesRequestsWithoutTheArgumentsTheSpecificationRequires) {
  DapClient c;
  expect_refused(c, "initialize", nullptr, "initialize needs arguments");
  expect_refused(c, "initialize", "vepro", "\"arguments\" must be an object");
  expect_refused(c, "initialize", json::object(), "initialize needs \"adapterID\"");
  expect_refused(c, "initialize", {{"adapterID", 7}}, "\"adapterID\" must be a string");
  expect_refused(c, "launch", nullptr, "launch needs arguments");
  launch(c);
  for (const Request& r : requests_with_required_arguments()) {
    SCOPED_TRACE(r.command);
    expect_refused(c, r.command, nullptr, r.command + " needs arguments");
    expect_refused(c, r.command, json::array({1}), "\"arguments\" must be an object");
    for (const auto& [key, value] : r.valid.items()) {
      json missing = r.valid;
      missing.erase(key);
      expect_refused(c, r.command, missing, r.command + " needs \"" + key + "\"");
      json wrong = r.valid;
      wrong[key] = wrong_type(value);
      const json refused = c.request(r.command, wrong);
      EXPECT_FALSE(refused["success"]) << wrong;
      EXPECT_EQ(refused["message"].get<std::string>().find("\"" + key + "\" must be "), 0u) << refused;
    }
  }
  // The required members of list elements, checked before any breakpoint changes.
  expect_refused(c, "setBreakpoints", {{"source", {{"path", kForever}}}, {"breakpoints", {{{"column", 1}}}}},
                 "breakpoints[0] needs \"line\"");
  expect_refused(c, "setBreakpoints", {{"source", {{"path", kForever}}}, {"breakpoints", {{{"line", "3"}}}}},
                 "\"line\" must be an integer");
  expect_refused(c, "setFunctionBreakpoints", {{"breakpoints", {{{"condition", "1"}}}}}, "breakpoints[0] needs \"name\"");
  expect_refused(c, "setDataBreakpoints", {{"breakpoints", {5}}}, "breakpoints[0] must be an object");
  // Nothing of that moved the program: no stopped event, kernel 0 still before its first instruction.
  EXPECT_EQ(c.events("stopped").size(), 1u);
  EXPECT_EQ(c.request("evaluate", {{"expression", "R(4)"}})["body"]["result"], "0");
  c.request("disconnect");
  EXPECT_EQ(c.finish(), 0) << c.log();
}

// Members the specification does not name are ignored, as it allows.
TEST(DapConformance, AnswersRequestsWithExtraArguments) {
  DapClient c;
  ASSERT_TRUE(c.request("initialize", {{"adapterID", "vepro"}, {"clientID", "test"}, {"somethingNew", {1, 2}}})["success"]);
  ASSERT_TRUE(c.request("launch", {{"program", kForever}, {"stopOnEntry", true}, {"__sessionId", "abc"}, {"type", "vepro"}})["success"]);
  c.request("configurationDone", {{"extra", true}});
  c.event("stopped", 0);
  for (const Request& r : requests_with_required_arguments()) {
    static const std::set<std::string> moves{"continue", "next", "stepIn", "stepOut", "stepBack", "reverseContinue", "pause"};
    if (moves.contains(r.command) || r.command == "setVariable" || r.command == "variables") continue;
    json extra = r.valid;
    extra["notInTheSpecification"] = {{"a", 1}};
    const json answered = c.request(r.command, extra);
    EXPECT_TRUE(answered["success"]) << r.command << " " << answered;
  }
  EXPECT_TRUE(c.request("threads", {{"extra", 1}})["success"]);
  c.request("disconnect", {{"restart", false}, {"terminateDebuggee", true}});
  EXPECT_EQ(c.finish(), 0) << c.log();
}

// Issue 28: the launch arguments the terminal refuses are refused over DAP too, before anything is assembled.
TEST(DapConformance, LaunchChecksItsArgumentsBeforeAssembling) {
  const std::string warns = kPrograms + "/warns.vasm";
  for (const json& bad : {json{{"kernels", 0}}, json{{"maxSteps", -1}}, json{{"safeZ", true}}, json{{"stopOnEntry", "yes"}}}) {
    DapClient c;
    c.request("initialize", {{"adapterID", "vepro"}});
    json arguments = bad;
    arguments["program"] = warns;
    const size_t from = c.seen();
    const json r = c.request("launch", arguments);
    EXPECT_FALSE(r["success"]) << bad;
    for (size_t i = from; i < c.seen(); ++i) EXPECT_NE(c.message(i)["type"], "event") << c.message(i);  // no output first
    c.request("disconnect");
    EXPECT_EQ(c.finish(), 0);
  }
  {  // the same program with good arguments: its warning is printed (so the refusals above came before it)
    DapClient c;
    c.request("initialize", {{"adapterID", "vepro"}});
    EXPECT_TRUE(c.request("launch", {{"program", warns}})["success"]);
    bool warned = false;
    for (const json& e : c.events("output")) warned |= e["body"]["output"].get<std::string>().find("never used") != std::string::npos;
    EXPECT_TRUE(warned);
    c.request("disconnect");
    EXPECT_EQ(c.finish(), 0);
  }
  const json messages[] = {"\"kernels\" must be 1..16", "\"maxSteps\" must be 0 (no limit) or more"};
  DapClient c;
  c.request("initialize", {{"adapterID", "vepro"}});
  EXPECT_EQ(c.request("launch", {{"program", kForever}, {"kernels", 0}})["message"], messages[0]);
  EXPECT_EQ(c.request("launch", {{"program", kForever}, {"maxSteps", -1}})["message"], messages[1]);
  EXPECT_EQ(c.request("launch", {{"program", kForever}, {"safeZ", 1023}})["message"], "safeZ 1023 is outside R(1)..R(1022)");
  EXPECT_TRUE(c.request("launch", {{"program", kForever}, {"safeZ", 6}})["success"]);  // a number, as documented
  c.request("disconnect");
  EXPECT_EQ(c.finish(), 0);
}

namespace {

std::string unbase64(const std::string& text) {
  static const std::string digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  uint32_t bits = 0;
  int held = 0;
  for (char ch : text) {
    if (ch == '=') break;
    bits = bits << 6 | static_cast<uint32_t>(digits.find(ch));
    if ((held += 6) >= 8) out.push_back(static_cast<char>(bits >> (held -= 8) & 0xff));
  }
  return out;
}

}  // namespace

// readMemory reads the code section as `x` shows it (the encoded instruction words), and a failed REPL command
// is an error response.
TEST(DapConformance, ReadMemoryReadsTheCodeAndAFailedReplCommandIsAnError) {
  DapClient c;
  launch(c);
  const std::string pc = c.request("stackTrace", {{"threadId", 0}})["body"]["stackFrames"][0]["instructionPointerReference"];
  const json read = c.request("readMemory", {{"memoryReference", pc}, {"count", 4}});
  ASSERT_TRUE(read["success"]) << read;
  EXPECT_EQ(read["body"]["unreadableBytes"], 0);
  const std::string bytes = unbase64(read["body"]["data"]);
  ASSERT_EQ(bytes.size(), 4u);
  uint32_t word = 0;
  for (int i = 3; i >= 0; --i) word = word << 8 | static_cast<uint8_t>(bytes[static_cast<size_t>(i)]);
  const json x = c.request("evaluate", {{"expression", "x/1x " + pc}, {"context", "repl"}});
  ASSERT_TRUE(x["success"]) << x;
  char hex[16];
  std::snprintf(hex, sizeof hex, "0x%08x", word);
  EXPECT_NE(x["body"]["result"].get<std::string>().find(hex), std::string::npos) << x << " " << hex;
  EXPECT_NE(word, 0u);

  const json failed = c.request("evaluate", {{"expression", "break NoSuchLabel"}, {"context", "repl"}});
  EXPECT_FALSE(failed["success"]) << failed;
  EXPECT_NE(failed["message"].get<std::string>().find("no label 'NoSuchLabel'"), std::string::npos) << failed;
  c.request("disconnect");
  EXPECT_EQ(c.finish(), 0) << c.log();
}
