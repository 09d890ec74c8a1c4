// The Table 5-10 style size summary and the progress bar.
#include "export/progress.h"
#include "export/summary_table.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>

namespace vepro::output {
namespace {

TEST(SizeTable, RatioIsImageOverRawStream) {
  output::SizeRow rabbit{"Rabbit", 220011, 1320066, 133433, 3907907, 31263256, std::nullopt, std::nullopt};
  EXPECT_NEAR(output::image_to_stream_ratio(rabbit), 133433.0 / 31263256, 1e-15);  // thesis eq. 5-1: 0.4 %
  rabbit.image_bytes = 150000;
  EXPECT_NEAR(output::image_to_stream_ratio(rabbit), 150000.0 / 31263256, 1e-15);
  EXPECT_EQ(output::image_to_stream_ratio(output::SizeRow{"empty", 0, 0, 0, 0, 0, std::nullopt, std::nullopt}), 0);
}

TEST(SizeTable, FormatsThesisRowsWithThousandsSeparators) {
  const std::string table = output::format_size_table({{"Rabbit", 220011, 1320066, 133433, 3907907, 31263256, std::nullopt, std::nullopt},
                                               {"Flower", 220022, 1320132, 128762, 4789165, 38313320, std::nullopt, std::nullopt}});
  EXPECT_NE(table.find("Rabbit"), std::string::npos);
  EXPECT_NE(table.find("31,263,256"), std::string::npos);
  EXPECT_NE(table.find("1,320,132"), std::string::npos);
  EXPECT_NE(table.find("0.427 %"), std::string::npos);
  EXPECT_NE(table.find("0.336 %"), std::string::npos);
  EXPECT_EQ(table.find("VEPRO image"), std::string::npos);  // no image sizes given: no such row
  std::istringstream lines(table);
  std::string line;
  std::size_t count = 0, width = 0;
  while (std::getline(lines, line)) {
    ++count;
    std::size_t chars = 0;
    for (char c : line) chars += (c & 0xC0) != 0x80;
    if (width == 0) width = chars;
    EXPECT_EQ(chars, width) << line;  // aligned columns
  }
  EXPECT_EQ(count, 7u);
}

TEST(SizeTable, ReadsRowsAndRejectsBadOnes) {
  std::istringstream good("case,base_commands,base_bytes,compressed_bytes,stream_commands,stream_bytes,image_bytes\n"
                          "Rabbit,1,6,3,10,80,5\n");
  const auto rows = output::read_size_rows(good);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].stream_bytes, 80u);
  EXPECT_EQ(rows[0].image_bytes, 5u);
  std::istringstream bad_header("case,x\n");
  EXPECT_THROW(output::read_size_rows(bad_header), std::runtime_error);
  std::istringstream bad_value("case,base_commands,base_bytes,compressed_bytes,stream_commands,stream_bytes\nR,1,2,-3,4,5\n");
  try {
    output::read_size_rows(bad_value);
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos);
  }
}

TEST(SizeTable, OptionalImageAndZstdColumnsInAnyOrder) {
  std::istringstream both("case,base_commands,base_bytes,compressed_bytes,stream_commands,stream_bytes,zstd_bytes,image_bytes\n"
                          "Rabbit,1,6,3,10,80,40,5\n");
  const auto rows = output::read_size_rows(both);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].zstd_bytes, 40u);
  EXPECT_EQ(rows[0].image_bytes, 5u);
  const std::string table = output::format_size_table(rows);
  const auto cell = [&](const std::string& label) {  // the last word of the row with this label
    const std::size_t row = table.find(label), end = table.find('\n', row);
    return row == std::string::npos ? "" : table.substr(table.rfind(' ', end) + 1, end - table.rfind(' ', end) - 1);
  };
  EXPECT_EQ(cell("Size of tool trajectory by zstd -19 (bytes)"), "40") << table;
  EXPECT_EQ(cell("Size of VEPRO image (bytes)"), "5") << table;
  std::istringstream zstd_only("case,base_commands,base_bytes,compressed_bytes,stream_commands,stream_bytes,zstd_bytes\n"
                               "R,1,6,3,10,80,40\n");
  const auto zstd_rows = output::read_size_rows(zstd_only);
  EXPECT_EQ(zstd_rows[0].zstd_bytes, 40u);
  EXPECT_FALSE(zstd_rows[0].image_bytes.has_value());
  std::istringstream twice("case,base_commands,base_bytes,compressed_bytes,stream_commands,stream_bytes,zstd_bytes,zstd_bytes\n");
  EXPECT_THROW(output::read_size_rows(twice), std::runtime_error);
  std::istringstream unknown("case,base_commands,base_bytes,compressed_bytes,stream_commands,stream_bytes,xz_bytes\n");
  EXPECT_THROW(output::read_size_rows(unknown), std::runtime_error);
}

std::string captured(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string text;
  for (int c; (c = std::fgetc(f)) != EOF;) text += static_cast<char>(c);
  return text;
}

TEST(Progress, SilentWhenNotATerminal) {
  std::FILE* f = std::tmpfile();
  {
    output::ProgressBar bar("work", 10, f);
    bar.advance(5);
  }
  EXPECT_EQ(captured(f), "");
  std::fclose(f);
}

TEST(Progress, DrawsOnlyWhenTheShownValueChangesAndEndsTheLine) {
  std::FILE* f = std::tmpfile();
  {
    output::ProgressBar bar("work", 4000, f, output::ProgressBar::Display::kAlways);
    for (int i = 0; i < 4000; ++i) bar.advance();
  }
  const std::string text = captured(f);
  std::size_t redraws = 0;
  for (char c : text) redraws += c == '\r';
  EXPECT_EQ(redraws, 1001u);  // 0.0 % .. 100.0 % in 0.1 % steps
  EXPECT_NE(text.find("work [##############################] 100.0 %\n"), std::string::npos);
  EXPECT_EQ(text.back(), '\n');
  std::fclose(f);
}

}  // namespace
}  // namespace vepro::output
