// vepro dap without an editor: Content-Length framing (malformed and hostile frames), and requests as a client
// sends them, each answer awaited (dap_running_test.cpp: the requests while a command runs).
#include <ext/stdio_filebuf.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "debugger/dap/framing.h"
#include "debugger/dap/server.h"
#include "dap_client.h"
#include "programs.h"

using nlohmann::json;
using vepro::debugger::dap::FrameError;
using vepro::debugger::dap::read_frame;
using vepro::debugger::testing::DapClient;
using vepro::debugger::testing::converse;

namespace {

std::string frame(const std::string& body) { return "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body; }

std::string requests(const std::vector<json>& list) {
  std::string out;
  int seq = 0;
  for (json r : list) {
    r["seq"] = ++seq;
    r["type"] = "request";
    out += frame(r.dump());
  }
  return out;
}

struct Served {
  std::vector<json> messages;
  std::string log;
  int status = 0;
  const json& response(const std::string& command) const {
    for (const json& m : messages)
      if (m["type"] == "response" && m["command"] == command) return m;
    throw std::runtime_error("no response to " + command);
  }
  std::vector<json> events(const std::string& name) const {
    std::vector<json> out;
    for (const json& m : messages)
      if (m["type"] == "event" && m["event"] == name) out.push_back(m);
    return out;
  }
};

Served serve(const std::string& input) {
  std::istringstream in(input);
  std::ostringstream out, log;
  Served s;
  s.status = vepro::debugger::dap::serve(in, out, log);
  std::istringstream frames(out.str());
  while (auto body = read_frame(frames)) s.messages.push_back(json::parse(*body));
  s.log = log.str();
  return s;
}

const std::string kCalls = vepro::debugger::testing::kPrograms + "/calls.vasm";

}  // namespace

TEST(DapFraming, ReadsFramesAndEndsCleanly) {
  std::istringstream in(frame("{}") + "Content-Type: x\r\nContent-Length: 2\r\n\r\n[]");
  EXPECT_EQ(read_frame(in), "{}");
  EXPECT_EQ(read_frame(in), "[]");
  EXPECT_EQ(read_frame(in), std::nullopt);
}

TEST(DapFraming, RefusesMalformedAndHostileHeaders) {
  for (const std::string bad : {"Content-Length: abc\r\n\r\n", "Content-Length: -5\r\n\r\n", "Content-Length: 12x\r\n\r\n",
                                "Content-Length: 99999999999999999999999\r\n\r\n", "Content-Length: 4294967296\r\n\r\n",
                                "Content-Type: json\r\n\r\n{}", "no colon here\r\n\r\n", "Content-Length: 10\r\n\r\n{}",
                                "Content-Length: 2\r\n"}) {
    std::istringstream in(bad);
    EXPECT_THROW(read_frame(in), FrameError) << bad;
  }
  std::istringstream endless(std::string(100000, 'x'));
  EXPECT_THROW(read_frame(endless), FrameError);
  std::istringstream big("Content-Length: 100\r\n\r\n" + std::string(100, ' '));
  EXPECT_THROW(read_frame(big, 99), FrameError);
}

TEST(DapServer, AnswersBadRequestsWithErrorsAndGoesOn) {
  Served s = serve(frame("{not json") + frame("[1,2]") + requests({{{"command", "frobnicate"}},
                                                                     {{"command", "launch"}, {"arguments", {{"program", 5}}}},
                                                                     {{"command", "launch"}, {"arguments", {{"program", "/no/such.vasm"}}}},
                                                                     {{"command", "stackTrace"}, {"arguments", {{"threadId", 0}}}},
                                                                     {{"command", "threads"}},
                                                                     {{"command", "disconnect"}}}));
  EXPECT_EQ(s.status, 0);
  ASSERT_EQ(s.messages.size(), 8u);
  EXPECT_FALSE(s.messages[0]["success"]);  // the bad JSON
  EXPECT_FALSE(s.messages[1]["success"]);  // the array
  EXPECT_EQ(s.response("frobnicate")["message"], "unknown command 'frobnicate'");
  EXPECT_EQ(s.messages[3]["message"], "\"program\" must be a string");
  EXPECT_NE(s.messages[4]["message"].get<std::string>().find("cannot read"), std::string::npos);
  EXPECT_EQ(s.response("stackTrace")["message"], "no program: launch one first");
  EXPECT_TRUE(s.response("threads")["success"]);
  EXPECT_TRUE(s.response("disconnect")["success"]);
  EXPECT_NE(s.log.find("not JSON"), std::string::npos);
}

// Found by fuzz/debugger/fuzz_dap: arguments nested a few hundred thousand levels (well inside the 16 MiB frame
// limit) overflowed the stack when the request was copied. Such a message is refused, and the session goes on.
TEST(DapServer, RefusesMessagesNestedTooDeep) {
  auto nested = [](int depth) {
    return R"({"seq":1,"type":"request","command":"threads","arguments":{"x":)" + std::string(depth, '[') +
           std::string(depth, ']') + "}}";
  };
  Served s = serve(frame(nested(300000)) + frame(nested(vepro::debugger::dap::kMaxNesting - 2)) +
                   requests({{{"command", "disconnect"}}}));
  EXPECT_EQ(s.status, 0);
  ASSERT_EQ(s.messages.size(), 3u);
  EXPECT_FALSE(s.messages[0]["success"]);
  EXPECT_EQ(s.messages[0]["message"], "a message nested deeper than 64 levels");
  EXPECT_TRUE(s.messages[1]["success"]) << s.messages[1];  // as deep as allowed: answered
  EXPECT_EQ(s.messages[1]["command"], "threads");
  EXPECT_NE(s.log.find("nested deeper than 64 levels"), std::string::npos) << s.log;
}

TEST(DapServer, StopsWithAMessageAtAFrameItCannotRead) {
  Served s = serve(requests({{{"command", "initialize"}, {"arguments", {{"adapterID", "vepro"}}}}}) + "Content-Length: 999999999999\r\n\r\n");
  EXPECT_EQ(s.status, 1);
  EXPECT_TRUE(s.response("initialize")["success"]);
  EXPECT_NE(s.log.find("exceeds the limit"), std::string::npos) << s.log;
}

TEST(DapServer, BreaksOnASourceLineAndShowsTheStateByName) {
  DapClient s;
  converse(s, {
      {{"command", "initialize"}, {"arguments", {{"adapterID", "vepro"}}}},
      {{"command", "launch"}, {"arguments", {{"program", kCalls}}}},
      {{"command", "setBreakpoints"},
       {"arguments", {{"source", {{"path", kCalls}}}, {"breakpoints", {{{"line", 35}, {"condition", "n == 1"}}, {{"line", 200}}}}}}},
      {{"command", "configurationDone"}},
      {{"command", "stackTrace"}, {"arguments", {{"threadId", 0}}}},
      {{"command", "scopes"}, {"arguments", {{"frameId", 0}}}},
      {{"command", "variables"}, {"arguments", {{"variablesReference", 1}}}},
      {{"command", "setVariable"}, {"arguments", {{"variablesReference", 1}, {"name", "depth"}, {"value", "n + 40"}}}},
      {{"command", "evaluate"}, {"arguments", {{"expression", "depth * 2"}, {"frameId", 0}, {"context", "watch"}}}},
      {{"command", "evaluate"}, {"arguments", {{"expression", "(1 +"}, {"context", "hover"}}}},
      {{"command", "disassemble"}, {"arguments", {{"memoryReference", "0x1b0"}, {"instructionCount", 2}}}},
      {{"command", "readMemory"}, {"arguments", {{"memoryReference", "0xc"}, {"count", 8}}}},
      {{"command", "disconnect"}},
  });
  EXPECT_EQ(s.finish(), 0) << s.log();
  const json& bps = s.response("setBreakpoints")["body"]["breakpoints"];
  EXPECT_TRUE(bps[0]["verified"]);
  EXPECT_EQ(bps[0]["line"], 35);
  EXPECT_FALSE(bps[1]["verified"]);
  std::vector<json> stopped = s.events("stopped");
  ASSERT_EQ(stopped.size(), 1u);
  EXPECT_EQ(stopped[0]["body"]["reason"], "breakpoint");
  EXPECT_EQ(stopped[0]["body"]["threadId"], 0);
  const json& frames = s.response("stackTrace")["body"]["stackFrames"];
  ASSERT_EQ(frames.size(), 3u);  // Lift, called from Cut, called from Loop
  EXPECT_EQ(frames[0]["name"], "Lift");
  EXPECT_EQ(frames[0]["line"], 35);
  EXPECT_EQ(frames[0]["source"]["path"], kCalls);
  EXPECT_EQ(frames[2]["line"], 18);
  bool named = false;
  for (const json& v : s.response("variables")["body"]["variables"])
    if (v["name"] == "n") named = v["value"] == "1" && v["type"] == "R(4)";
  EXPECT_TRUE(named);
  EXPECT_EQ(s.response("setVariable")["body"]["value"], "41");
  EXPECT_EQ(s.response("evaluate")["body"]["result"], "82");
  const json& code = s.response("disassemble")["body"]["instructions"];
  EXPECT_EQ(code[0]["instruction"], "MOV depth,n");
  EXPECT_EQ(code[0]["symbol"], "Lift");
  EXPECT_EQ(s.response("readMemory")["body"]["data"], "AAAAAAAAAAA=");  // YS: 0, 0
}

TEST(DapServer, HitConditionsLogPointsStepOutDataBreakpointsAndReverse) {
  DapClient s;
  converse(s, {
      {{"command", "initialize"}, {"arguments", {{"adapterID", "vepro"}}}},
      {{"command", "launch"}, {"arguments", {{"program", kCalls}}}},
      {{"command", "setFunctionBreakpoints"}, {"arguments", {{"breakpoints", {{{"name", "Lift"}, {"hitCondition", "2"}}, {{"name", "Nope"}}}}}}},
      {{"command", "setBreakpoints"},
       {"arguments", {{"source", {{"path", kCalls}}}, {"breakpoints", {{{"line", 19}, {"logMessage", "n is {n}, {nope}"}}}}}}},
      {{"command", "configurationDone"}},
      {{"command", "evaluate"}, {"arguments", {{"expression", "n"}}}},
      {{"command", "stepOut"}, {"arguments", {{"threadId", 0}}}},
      {{"command", "stackTrace"}, {"arguments", {{"threadId", 0}}}},
      {{"command", "dataBreakpointInfo"}, {"arguments", {{"name", "n"}}}},
      {{"command", "setDataBreakpoints"}, {"arguments", {{"breakpoints", {{{"dataId", "0:n"}}, {{"dataId", "bogus"}}}}}}},
      {{"command", "continue"}, {"arguments", {{"threadId", 0}}}},
      {{"command", "evaluate"}, {"arguments", {{"expression", "n"}}}},
      {{"command", "reverseContinue"}, {"arguments", {{"threadId", 0}}}},
      {{"command", "stackTrace"}, {"arguments", {{"threadId", 0}}}},
      {{"command", "evaluate"}, {"arguments", {{"expression", "n"}}}},
      {{"command", "terminate"}},
      {{"command", "disconnect"}},
  });
  EXPECT_EQ(s.finish(), 0) << s.log();
  const json& functions = s.response("setFunctionBreakpoints")["body"]["breakpoints"];
  EXPECT_TRUE(functions[0]["verified"]);
  EXPECT_EQ(functions[1]["message"], "no label 'Nope'");
  std::vector<json> stopped = s.events("stopped");
  ASSERT_EQ(stopped.size(), 4u);
  EXPECT_EQ(stopped[0]["body"]["reason"], "breakpoint");  // the second hit of Lift
  EXPECT_EQ(stopped[1]["body"]["reason"], "step");        // out of Lift
  EXPECT_EQ(stopped[2]["body"]["reason"], "data breakpoint");
  EXPECT_EQ(stopped[3]["body"]["reason"], "breakpoint");  // back at the log point's line
  std::vector<std::string> evaluated, lines;
  for (const json& m : s.messages()) {
    if (m["type"] == "response" && m["command"] == "evaluate") evaluated.push_back(m["body"]["result"]);
    if (m["type"] == "response" && m["command"] == "stackTrace") lines.push_back(std::to_string(m["body"]["stackFrames"][0]["line"].get<int>()));
  }
  EXPECT_EQ(evaluated, (std::vector<std::string>{"1", "2", "1"}));
  EXPECT_EQ(lines, (std::vector<std::string>{"32", "19"}));
  std::string console;
  for (const json& e : s.events("output")) console += e["body"]["output"].get<std::string>();
  EXPECT_NE(console.find("n is 0, <"), std::string::npos) << console;
  EXPECT_NE(console.find("no symbol, register or flag 'nope'"), std::string::npos) << console;
  EXPECT_NE(console.find("n is 1,"), std::string::npos) << console;
  EXPECT_EQ(s.response("dataBreakpointInfo")["body"]["dataId"], "0:n");
  const json& data = s.response("setDataBreakpoints")["body"]["breakpoints"];
  EXPECT_TRUE(data[0]["verified"]);
  EXPECT_FALSE(data[1]["verified"]);
  EXPECT_EQ(s.events("terminated").size(), 1u);
}

TEST(DapServer, StopsOnEntryReportsAFaultInItsKernelAndRestarts) {
  const std::string fault = vepro::debugger::testing::kPrograms + "/fault.vasm";
  DapClient s;
  converse(s, {
      {{"command", "initialize"}, {"arguments", {{"adapterID", "vepro"}}}},
      {{"command", "launch"}, {"arguments", {{"program", fault}, {"stopOnEntry", true}, {"kernels", 2}}}},
      {{"command", "configurationDone"}},
      {{"command", "threads"}},
      {{"command", "continue"}, {"arguments", {{"threadId", 0}}}},
      {{"command", "continue"}, {"arguments", {{"threadId", 1}}}},
      {{"command", "continue"}, {"arguments", {{"threadId", 0}}}},
      {{"command", "restart"}},
      {{"command", "evaluate"}, {"arguments", {{"expression", "PC"}}}},
      {{"command", "disconnect"}},
  });
  EXPECT_EQ(s.finish(), 0) << s.log();
  std::vector<json> stopped = s.events("stopped");
  ASSERT_EQ(stopped.size(), 4u);
  EXPECT_EQ(stopped[0]["body"]["reason"], "entry");
  EXPECT_EQ(stopped[1]["body"]["reason"], "exception");  // in kernel 1, where the fault happened
  EXPECT_EQ(stopped[1]["body"]["threadId"], 1);
  EXPECT_EQ(stopped[2]["body"]["reason"], "exception");  // kernel 0 meets it at WAI
  EXPECT_EQ(stopped[2]["body"]["threadId"], 0);
  EXPECT_EQ(stopped[3]["body"]["reason"], "entry");      // after the restart
  EXPECT_EQ(s.response("threads")["body"]["threads"].size(), 2u);
  std::string errors;
  for (const json& e : s.events("output"))
    if (e["body"]["category"] == "stderr") errors += e["body"]["output"].get<std::string>();
  EXPECT_NE(errors.find("kernel 1 faulted: kernel 1 at 0x134 (" + fault + ":15)"), std::string::npos) << errors;
  ASSERT_EQ(s.events("exited").size(), 1u);  // the third continue ends the program with the fault
  EXPECT_EQ(s.events("exited")[0]["body"]["exitCode"], 3);
  EXPECT_EQ(s.response("evaluate")["body"]["result"], std::to_string(0x100));
}

