// Golden tests: each cases/*.vasm file states its expected encoding, data or diagnostics in comments.
//   ; expect-words: 15490000 00000001 ...     code words in order (hex), over all such lines
//   ; expect-data: 0x100 0000000A ...         one memory segment: address, then its words
//   ; expect-error: 3:9: text                 an error at line:column whose message contains text
//   ; expect-warning: 3:9: text               likewise for a warning
// A file with no expect-error must assemble; every error and warning must be expected.
#include "assembler/assembler.h"
#include "assembler/syntax.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <sstream>

namespace vepro::assembler {
namespace {

namespace fs = std::filesystem;

struct Expected {
  std::vector<uint32_t> words;
  bool has_words = false;
  std::vector<object::Segment> data;
  struct Message {
    uint32_t line, column;
    std::string text;
  };
  std::vector<Message> errors, warnings;
};

Expected parse_expectations(const std::string& source) {
  Expected e;
  std::istringstream in(source);
  std::string line;
  auto after = [&](const std::string& key) -> std::optional<std::string> {
    auto at = line.find("; " + key + ":");
    if (at == std::string::npos) return std::nullopt;
    return line.substr(at + key.size() + 3);
  };
  while (std::getline(in, line)) {
    if (auto rest = after("expect-words")) {
      e.has_words = true;
      std::istringstream words(*rest);
      std::string w;
      while (words >> w) e.words.push_back(static_cast<uint32_t>(std::stoul(w, nullptr, 16)));
    } else if (auto rest = after("expect-data")) {
      std::istringstream words(*rest);
      std::string w;
      object::Segment s;
      words >> w;
      s.address = static_cast<uint32_t>(std::stoul(w, nullptr, 16));
      while (words >> w) s.words.push_back(static_cast<uint32_t>(std::stoul(w, nullptr, 16)));
      e.data.push_back(s);
    } else {
      for (auto [key, list] : {std::pair{"expect-error", &e.errors}, std::pair{"expect-warning", &e.warnings}}) {
        if (auto rest = after(key)) {
          Expected::Message m{};
          char colon;
          std::istringstream where(*rest);
          where >> m.line >> colon >> m.column >> colon;
          std::getline(where, m.text);
          m.text.erase(0, m.text.find_first_not_of(' '));
          list->push_back(m);
        }
      }
    }
  }
  return e;
}

// Each diagnostic of `severity` must be expected, and each expectation met exactly once.
void check_messages(const Result& r, Diagnostic::Severity severity, const std::vector<Expected::Message>& expected, const char* what) {
  std::vector<bool> met(expected.size(), false);
  for (const Diagnostic& d : r.diagnostics) {
    if (d.severity != severity) continue;
    bool found = false;
    for (size_t k = 0; k < expected.size() && !found; ++k) {
      if (!met[k] && expected[k].line == d.line && expected[k].column == d.column && d.message.find(expected[k].text) != std::string::npos) met[k] = found = true;
    }
    EXPECT_TRUE(found) << "unexpected " << what << ": " << format(d);
  }
  for (size_t k = 0; k < expected.size(); ++k)
    EXPECT_TRUE(met[k]) << "missing " << what << " " << expected[k].line << ":" << expected[k].column << ": " << expected[k].text;
}

std::string hex_words(const std::vector<uint32_t>& words) {
  std::string s;
  char buf[12];
  for (uint32_t w : words) {
    std::snprintf(buf, sizeof buf, "%08X ", w);
    s += buf;
  }
  return s;
}

class GoldenCase : public testing::TestWithParam<std::string> {};

TEST_P(GoldenCase, AssemblesAsAnnotated) {
  const std::string path = std::string(VEPRO_CASES_DIR) + "/" + GetParam() + ".vasm";
  auto source = read_whole_file(path);
  ASSERT_TRUE(source) << path;
  const Expected e = parse_expectations(*source);
  const Result r = assemble(*source, path);
  check_messages(r, Diagnostic::Severity::error, e.errors, "error");
  check_messages(r, Diagnostic::Severity::warning, e.warnings, "warning");
  if (!e.errors.empty()) {
    EXPECT_FALSE(r.ok());
    return;
  }
  ASSERT_TRUE(r.ok());
  if (e.has_words) {
    EXPECT_EQ(hex_words(r.program->code), hex_words(e.words));
  }
  if (!e.data.empty()) {
    EXPECT_EQ(r.program->memory, e.data);
  }
}

std::vector<std::string> case_names() {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(VEPRO_CASES_DIR))
    if (entry.path().extension() == ".vasm") names.push_back(entry.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

INSTANTIATE_TEST_SUITE_P(Cases, GoldenCase, testing::ValuesIn(case_names()), [](const auto& info) {
  std::string name = info.param;
  std::replace_if(name.begin(), name.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); }, '_');
  return name;
});

}  // namespace
}  // namespace vepro::assembler

namespace vepro::assembler::detail {
namespace {

// The parser's directive numbering follows isa::kDirectives, the single list of directive names.
TEST(Keywords, EveryDirectiveAndMnemonicIsFoundInAnyCase) {
  for (size_t k = 0; k < std::size(isa::kDirectives); ++k) {
    std::string lower(isa::kDirectives[k].name);
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    const Keyword* kw = find_keyword(lower);
    ASSERT_NE(kw, nullptr) << lower;
    EXPECT_TRUE(kw->is_directive);
    EXPECT_EQ(static_cast<size_t>(kw->directive), k) << lower;
  }
  for (const isa::Row& r : isa::kRows) {
    const Keyword* kw = find_keyword(r.mnemonic);
    ASSERT_NE(kw, nullptr) << r.mnemonic;
    EXPECT_FALSE(kw->is_directive);
  }
  EXPECT_EQ(find_keyword("Loop"), nullptr);
  EXPECT_TRUE(is_reserved("clr") && is_reserved("ZF") && is_reserved("b0101") && is_reserved("K3"));
  EXPECT_FALSE(is_reserved("r") || is_reserved("Kx") || is_reserved("b2"));
}

}  // namespace
}  // namespace vepro::assembler::detail
