// The multi-axis ΔY10 container: a directory of named axes followed by their images, plus word-file I/O.
#include "container.h"

#include <cerrno>
#include <cstring>
#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <set>

namespace vepro::dy10 {
namespace {

uint64_t name_words(std::size_t bytes) { return (bytes + 3) / 4; }

void check_name(const std::string& name, std::string_view where) {
  if (name.empty() || name.size() > kMaxAxisName || name.find('\0') != std::string::npos)
    throw Error(fmt::format("{}: axis name '{}' must be 1..{} bytes without NUL", where, name, kMaxAxisName));
}

// Reads words sequentially and names the word of every refusal.
class WordReader {
 public:
  explicit WordReader(std::span<const uint32_t> words) : words_(words) {}
  uint64_t position() const { return at_; }
  uint32_t next(std::string_view what) {
    if (at_ >= words_.size())
      throw Error(fmt::format("word {}: container truncated: {} missing", at_, what));
    return words_[at_++];
  }

 private:
  std::span<const uint32_t> words_;
  uint64_t at_ = 0;
};

}  // namespace

bool is_container(std::span<const uint32_t> words) {
  return words.size() >= 2 && words[0] == kContainerMagic && words[1] == kContainerMagic2;
}

std::vector<uint32_t> write_container(std::span<const Axis> axes, std::optional<int> order) {
  if (axes.empty()) throw Error("container: there are no axes to write");
  std::set<std::string> names;
  std::vector<std::vector<std::vector<uint32_t>>> images(axes.size());
  for (std::size_t a = 0; a < axes.size(); ++a) {
    check_name(axes[a].name, "container");
    if (!names.insert(axes[a].name).second)
      throw Error(fmt::format("container: axis name '{}' appears twice", axes[a].name));
    const std::span<const int64_t> samples = axes[a].samples;
    std::size_t start = 0;
    do {
      const auto part = samples.subspan(start, std::min<std::size_t>(kMaxSamples, samples.size() - start));
      try {
        images[a].push_back(order ? encode(part, *order) : encode_auto(part));
      } catch (const Error& e) {
        throw Error(fmt::format("axis '{}', samples from {}: {}", axes[a].name, start, e.what()));
      }
      start += part.size();
    } while (start < samples.size());
  }

  std::vector<uint32_t> out{kContainerMagic, kContainerMagic2, kContainerVersion, static_cast<uint32_t>(axes.size())};
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const std::string& name = axes[a].name;
    out.push_back(static_cast<uint32_t>(name.size()));
    std::vector<uint32_t> packed(name_words(name.size()), 0);
    for (std::size_t i = 0; i < name.size(); ++i)
      packed[i / 4] |= static_cast<uint32_t>(static_cast<unsigned char>(name[i])) << (8 * (i % 4));
    out.insert(out.end(), packed.begin(), packed.end());
    uint64_t words = 0;
    for (const auto& image : images[a]) words += image.size();
    if (words > UINT32_MAX) throw Error(fmt::format("container: axis '{}' needs more than 2^32 words", name));
    out.push_back(static_cast<uint32_t>(images[a].size()));
    out.push_back(static_cast<uint32_t>(words));
  }
  for (const auto& axis : images)
    for (const auto& image : axis) out.insert(out.end(), image.begin(), image.end());
  return out;
}

std::vector<ContainerAxis> read_container(std::span<const uint32_t> words) {
  if (!is_container(words)) throw Error("word 0: not a ΔY10 container (the magic words \"DY10AXES\" are missing)");
  WordReader reader(words);
  reader.next("magic");
  reader.next("magic");
  if (const uint32_t version = reader.next("version"); version != kContainerVersion)
    throw Error(fmt::format("word 2: container version {} is not the supported version {}", version, kContainerVersion));
  const uint32_t axis_count = reader.next("axis count");
  if (axis_count == 0) throw Error("word 3: the container holds no axes");

  struct Entry {
    uint32_t images, words;
    uint64_t directory_word;
  };
  std::vector<ContainerAxis> axes;
  std::vector<Entry> entries;
  std::set<std::string> names;
  for (uint32_t a = 0; a < axis_count; ++a) {
    const uint64_t entry_word = reader.position();
    const uint32_t bytes = reader.next("axis name length");
    if (bytes == 0 || bytes > kMaxAxisName)
      throw Error(fmt::format("word {}: axis name length {} is outside 1..{}", entry_word, bytes, kMaxAxisName));
    std::string name;
    for (uint64_t w = 0; w < name_words(bytes); ++w) {
      const uint64_t word_at = reader.position();
      const uint32_t word = reader.next("axis name");
      for (int i = 0; i < 4; ++i) {
        const char c = static_cast<char>(word >> (8 * i) & 0xFF);
        const bool inside = w * 4 + i < bytes;
        if (inside == (c == '\0'))
          throw Error(fmt::format("word {}: axis name byte {} must be {}", word_at, w * 4 + i,
                                  inside ? "non-NUL" : "NUL padding"));
        if (inside) name += c;
      }
    }
    if (!names.insert(name).second) throw Error(fmt::format("word {}: axis name '{}' appears twice", entry_word, name));
    const uint32_t images = reader.next("image count");
    if (images == 0) throw Error(fmt::format("word {}: axis '{}' has no images", reader.position() - 1, name));
    entries.push_back({images, reader.next("word count"), entry_word});
    axes.push_back({std::move(name), {}, {}});
  }

  uint64_t at = reader.position();
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const Entry& entry = entries[a];
    if (at + entry.words > words.size())
      throw Error(fmt::format("word {}: axis '{}' claims {} words from word {}, past the {} words given",
                              entry.directory_word, axes[a].name, entry.words, at, words.size()));
    const uint64_t end = at + entry.words;
    for (uint32_t i = 0; i < entry.images; ++i) {
      const auto rest = words.subspan(at, end - at);
      Decoded image;
      try {
        image = decode(rest);
      } catch (const Error& e) {
        throw Error(fmt::format("axis '{}' image {} at word {}: {}", axes[a].name, i, at, e.what()));
      }
      if (i + 1 < entry.images && image.samples.size() != kMaxSamples)
        throw Error(fmt::format("word {}: axis '{}' image {} holds {} samples; all but the last must hold {}", at,
                                axes[a].name, i, image.samples.size(), kMaxSamples));
      axes[a].images.push_back(rest.first(image.words_used));
      axes[a].samples.insert(axes[a].samples.end(), image.samples.begin(), image.samples.end());
      at += image.words_used;
    }
    if (at != end)
      throw Error(fmt::format("word {}: axis '{}' claims {} words but its images end at word {}",
                              entry.directory_word, axes[a].name, entry.words, at));
  }
  if (at != words.size())
    throw Error(fmt::format("word {}: {} words of trailing garbage after the last axis", at, words.size() - at));
  return axes;
}

std::vector<uint32_t> read_word_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw Error(fmt::format("{}: cannot open for reading: {}", path.string(), std::strerror(EISDIR)));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(fmt::format("{}: cannot open for reading: {}", path.string(), std::strerror(errno)));
  const std::vector<unsigned char> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) throw Error(fmt::format("{}: read error", path.string()));
  if (bytes.size() % 4 != 0)
    throw Error(fmt::format("{}: {} bytes is not a whole number of 32-bit words", path.string(), bytes.size()));
  std::vector<uint32_t> words(bytes.size() / 4);
  for (std::size_t i = 0; i < words.size(); ++i)
    words[i] = uint32_t{bytes[4 * i]} | uint32_t{bytes[4 * i + 1]} << 8 | uint32_t{bytes[4 * i + 2]} << 16 |
               uint32_t{bytes[4 * i + 3]} << 24;
  return words;
}

void write_word_file(const std::filesystem::path& path, std::span<const uint32_t> words) {
  std::vector<char> bytes(words.size() * 4);
  for (std::size_t i = 0; i < words.size(); ++i)
    for (int b = 0; b < 4; ++b) bytes[4 * i + b] = static_cast<char>(words[i] >> (8 * b) & 0xFF);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw Error(fmt::format("{}: cannot open for writing: {}", path.string(), std::strerror(errno)));
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out.flush()) throw Error(fmt::format("{}: write error: {}", path.string(), std::strerror(errno)));
}

}  // namespace vepro::dy10
