// The multi-axis container: layout, round trip, refusal of lying directories, and word files.
#include "dy10/container.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace vepro::dy10 {
namespace {

using ::testing::ElementsAreArray;
using ::testing::HasSubstr;

std::vector<Axis> two_axes() {
  Axis x{"X", {}}, z{"Zspindle", {}};
  for (int64_t k = 0; k < 500; ++k) {
    x.samples.push_back(k * k / 7);
    z.samples.push_back(1000 - 3 * k);
  }
  return {x, z};
}

std::string error_of(std::span<const uint32_t> words) {
  try {
    read_container(words);
  } catch (const Error& e) {
    return e.what();
  }
  return "accepted";
}

TEST(Dy10Container, LayoutIsDirectoryThenImages) {
  const std::vector<Axis> axes = two_axes();
  const std::vector<uint32_t> words = write_container(axes, 2);
  const std::vector<uint32_t> x = encode(axes[0].samples, 2), z = encode(axes[1].samples, 2);
  std::vector<uint32_t> expected = {kContainerMagic, kContainerMagic2, 1, 2,
                                    1, 'X', 1, static_cast<uint32_t>(x.size()),
                                    8, 'Z' | 's' << 8 | 'p' << 16 | 'i' << 24, 'n' | 'd' << 8 | 'l' << 16 | 'e' << 24,
                                    1, static_cast<uint32_t>(z.size())};
  expected.insert(expected.end(), x.begin(), x.end());
  expected.insert(expected.end(), z.begin(), z.end());
  EXPECT_THAT(words, ElementsAreArray(expected));
  EXPECT_TRUE(is_container(words));
  EXPECT_FALSE(is_container(x));
}

TEST(Dy10Container, RoundTripsWithAutoOrderPerAxis) {
  const std::vector<Axis> axes = two_axes();
  const std::vector<uint32_t> words = write_container(axes, std::nullopt);
  const std::vector<ContainerAxis> back = read_container(words);
  ASSERT_EQ(back.size(), 2u);
  for (std::size_t a = 0; a < 2; ++a) {
    EXPECT_EQ(back[a].name, axes[a].name);
    EXPECT_THAT(back[a].samples, ElementsAreArray(axes[a].samples));
    ASSERT_EQ(back[a].images.size(), 1u);
    EXPECT_THAT(back[a].images[0], ElementsAreArray(encode_auto(axes[a].samples)));
  }
}

TEST(Dy10Container, EmptyAxisIsOneEmptyImage) {
  const std::vector<Axis> axes = {{"A", {}}};
  const std::vector<uint32_t> words = write_container(axes, 0);
  EXPECT_THAT(words, ElementsAreArray({kContainerMagic, kContainerMagic2, 1u, 1u, 1u, uint32_t{'A'}, 1u, 3u, 0u,
                                       0u, 3u}));
  EXPECT_TRUE(read_container(words)[0].samples.empty());
}

TEST(Dy10Container, RefusesBadAxesOnWrite) {
  EXPECT_THROW(write_container(std::vector<Axis>{}, 0), Error);
  EXPECT_THROW(write_container(std::vector<Axis>{{"", {1}}}, 0), Error);
  EXPECT_THROW(write_container(std::vector<Axis>{{"X", {1}}, {"X", {2}}}, 0), Error);
  EXPECT_THROW(write_container(std::vector<Axis>{{std::string(65, 'a'), {1}}}, 0), Error);
  EXPECT_THROW(write_container(std::vector<Axis>{{"X", {int64_t{1} << 40}}}, 1), Error);
}

TEST(Dy10Container, RefusesLyingDirectories) {
  const std::vector<uint32_t> good = write_container(two_axes(), 2);
  for (std::size_t size = 0; size < good.size(); ++size)
    EXPECT_THROW(read_container(std::span(good).first(size)), Error) << size;

  std::vector<uint32_t> words = good;
  words[2] = 2;
  EXPECT_THAT(error_of(words), HasSubstr("version 2"));
  words = good;
  words[3] = 0;
  EXPECT_THAT(error_of(words), HasSubstr("no axes"));
  words = good;
  words[7] += 1;  // X claims one word more than its image
  EXPECT_THAT(error_of(words), HasSubstr("axis 'X' claims"));
  words = good;
  words[6] = 2;  // X claims two images
  EXPECT_THAT(error_of(words), HasSubstr("axis 'X' image 0 holds 500 samples; all but the last"));
  words = good;
  words[5] = 'X' | 'Y' << 8;  // a name byte inside the padding
  EXPECT_THAT(error_of(words), HasSubstr("NUL padding"));
  words = good;
  words[8] = 0;
  EXPECT_THAT(error_of(words), HasSubstr("axis name length 0"));
  words = good;
  words.push_back(0);
  EXPECT_THAT(error_of(words), HasSubstr("trailing garbage"));
  words = good;
  words[13] ^= 1u << 27;  // the X image's order
  EXPECT_THAT(error_of(words), HasSubstr("axis 'X' image 0 at word 13"));
}

TEST(Dy10Container, WordFilesAreLittleEndian) {
  const auto path = std::filesystem::temp_directory_path() / ("dy10_words_" + std::to_string(::getpid()));
  write_word_file(path, std::vector<uint32_t>{0x04030201, 0xA0B0C0D0});
  std::ifstream in(path, std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(in), {}};
  EXPECT_EQ(bytes, std::string("\x01\x02\x03\x04\xD0\xC0\xB0\xA0", 8));
  EXPECT_THAT(read_word_file(path), ElementsAreArray({0x04030201u, 0xA0B0C0D0u}));
  std::ofstream(path, std::ios::binary | std::ios::app) << 'x';
  EXPECT_THROW(read_word_file(path), Error);
  std::filesystem::remove(path);
  EXPECT_THROW(read_word_file(path), Error);
}

}  // namespace
}  // namespace vepro::dy10
