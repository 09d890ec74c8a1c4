// The multi-axis ΔY10 container (one or more images per named axis) and little-endian word files.
#pragma once

#include "dy10.h"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace vepro::dy10 {

// The container's first two words, "DY10" "AXES" as bytes. No bare image can start like this: its w1 counts LF
// words, at most 2^29 for 2^28 items of 64 bits, far below the second magic word.
inline constexpr uint32_t kContainerMagic = 0x30315944;
inline constexpr uint32_t kContainerMagic2 = 0x53455841;
inline constexpr uint32_t kContainerVersion = 1;
inline constexpr std::size_t kMaxAxisName = 64;  // bytes

struct Axis {
  std::string name;
  std::vector<int64_t> samples;
};

// One axis as read back: its samples and the images (views into the container's words) they came from.
struct ContainerAxis {
  std::string name;
  std::vector<int64_t> samples;
  std::vector<std::span<const uint32_t>> images;
};

bool is_container(std::span<const uint32_t> words);

// Each axis is split into images of at most 2^28-1 samples (every image but the last holds exactly that many),
// each encoded at `order`, or at its own smallest order when `order` is nullopt.
std::vector<uint32_t> write_container(std::span<const Axis> axes, std::optional<int> order);

// Validates the whole container, every image included, and decodes it; throws Error naming the word.
std::vector<ContainerAxis> read_container(std::span<const uint32_t> words);

// Files are words in order, each little-endian. Throws Error naming the file.
std::vector<uint32_t> read_word_file(const std::filesystem::path& path);
void write_word_file(const std::filesystem::path& path, std::span<const uint32_t> words);

}  // namespace vepro::dy10
