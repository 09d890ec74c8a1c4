// PNG encoding per RFC 2083 with a zlib (RFC 1950) stream of stored deflate (RFC 1951) blocks.
#include "png.h"

#include <algorithm>
#include <array>
#include <string_view>

namespace vepro::cases {
namespace {

void put32(std::vector<std::uint8_t>& v, std::uint32_t x) {
  for (int shift = 24; shift >= 0; shift -= 8) v.push_back(static_cast<std::uint8_t>(x >> shift));
}

void chunk(std::ostream& out, std::string_view type, const std::vector<std::uint8_t>& data) {
  std::vector<std::uint8_t> bytes;
  put32(bytes, static_cast<std::uint32_t>(data.size()));
  bytes.insert(bytes.end(), type.begin(), type.end());
  bytes.insert(bytes.end(), data.begin(), data.end());
  put32(bytes, crc32(bytes.data() + 4, bytes.size() - 4));
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace

std::uint32_t crc32(const std::uint8_t* data, std::size_t size, std::uint32_t crc) {
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t n = 0; n < 256; ++n) {
      std::uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[n] = c;
    }
    return t;
  }();
  crc = ~crc;
  for (std::size_t i = 0; i < size; ++i) crc = table[(crc ^ data[i]) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

void write_png(std::ostream& out, const Image& image) {
  out.write("\x89PNG\r\n\x1a\n", 8);
  std::vector<std::uint8_t> header;
  put32(header, static_cast<std::uint32_t>(image.width));
  put32(header, static_cast<std::uint32_t>(image.height));
  header.insert(header.end(), {8, 2, 0, 0, 0});  // 8-bit RGB, deflate, adaptive filtering, no interlace
  chunk(out, "IHDR", header);

  std::vector<std::uint8_t> raw;  // each row: filter type 0 (none), then RGB triples
  raw.reserve(static_cast<std::size_t>(image.height) * (1 + 3 * image.width));
  for (int y = 0; y < image.height; ++y) {
    raw.push_back(0);
    for (int x = 0; x < image.width; ++x) {
      const Rgb& p = image.at(x, y);
      raw.insert(raw.end(), {p.r, p.g, p.b});
    }
  }
  std::vector<std::uint8_t> zlib{0x78, 0x01};
  constexpr std::size_t kMaxStored = 65535;
  for (std::size_t pos = 0;; pos += kMaxStored) {
    const std::size_t n = std::min(kMaxStored, raw.size() - pos);
    const bool last = pos + n >= raw.size();
    zlib.insert(zlib.end(), {static_cast<std::uint8_t>(last ? 1 : 0), static_cast<std::uint8_t>(n),
                             static_cast<std::uint8_t>(n >> 8), static_cast<std::uint8_t>(~n),
                             static_cast<std::uint8_t>(~n >> 8)});
    zlib.insert(zlib.end(), raw.begin() + static_cast<std::ptrdiff_t>(pos), raw.begin() + static_cast<std::ptrdiff_t>(pos + n));
    if (last) break;
  }
  std::uint32_t a = 1, b = 0;  // Adler-32 of the uncompressed data
  for (std::uint8_t byte : raw) {
    a = (a + byte) % 65521;
    b = (b + a) % 65521;
  }
  put32(zlib, (b << 16) | a);
  chunk(out, "IDAT", zlib);
  chunk(out, "IEND", {});
}

}  // namespace vepro::cases
