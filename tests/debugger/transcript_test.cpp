// Scripted sessions against their expected transcripts (scripts/NAME.dbg -> scripts/NAME.expected), replayed
// twice to show the output is deterministic. VEPRO_UPDATE_TRANSCRIPTS=1 rewrites the expected files.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "debugger/commands.h"
#include "programs.h"

using namespace vepro::debugger::testing;

namespace {

class Transcript : public ::testing::TestWithParam<std::string> {};

TEST_P(Transcript, MatchesTheExpectedOneEveryTime) {
  const std::string base = kScripts + "/" + GetParam();
  const std::string script = read_text(base + ".dbg");
  const std::string first = transcript(program_of_script(script), script);
  EXPECT_EQ(transcript(program_of_script(script), script), first) << "a replay printed something else";
  if (std::getenv("VEPRO_UPDATE_TRANSCRIPTS")) {
    std::ofstream(base + ".expected", std::ios::binary) << first;
    GTEST_SKIP() << "rewrote " << base << ".expected";
  }
  EXPECT_EQ(first, read_text(base + ".expected"));
}

INSTANTIATE_TEST_SUITE_P(Scripts, Transcript, ::testing::Values("thesis", "calls", "fault", "errors", "state", "kernels", "edit", "blocks", "small"));

}  // namespace

// Tab completion: command names for the first word, the program's names, flags and keywords after it.
TEST(Completion, OffersCommandsThenNames) {
  vepro::debugger::Session session(program("calls"), options());
  vepro::debugger::Debugger debugger(session);
  using Words = std::vector<std::string>;
  EXPECT_EQ(debugger.completions("br", 0), Words{"break"});
  EXPECT_EQ(debugger.completions("  c", 2), (Words{"continue", "curve"}));
  EXPECT_EQ(debugger.completions("print de", 6), Words{"depth"});
  EXPECT_EQ(debugger.completions("break L", 6), (Words{"LI", "LT", "Lift", "Loop"}));
  EXPECT_EQ(debugger.completions("watch Z", 6), Words{"ZF"});
  EXPECT_EQ(debugger.completions("regs --j", 5), Words{"--json"});
  EXPECT_TRUE(debugger.completions("frobnicate", 0).empty());
  EXPECT_TRUE(debugger.completions("print qq", 6).empty());
}
