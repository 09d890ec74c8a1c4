// Scripted sessions against their expected transcripts (scripts/NAME.dbg -> scripts/NAME.expected), replayed
// twice to show the output is deterministic. VEPRO_UPDATE_TRANSCRIPTS=1 rewrites the expected files.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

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

INSTANTIATE_TEST_SUITE_P(Scripts, Transcript, ::testing::Values("thesis", "calls", "fault", "errors"));

}  // namespace
