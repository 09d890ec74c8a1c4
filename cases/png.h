// RGB images and a dependency-free PNG writer (zlib stream of stored deflate blocks).
#pragma once

#include <cstdint>
#include <ostream>
#include <vector>

namespace vepro::cases {

struct Rgb {
  std::uint8_t r = 255, g = 255, b = 255;
  bool operator==(const Rgb&) const = default;
};

struct Image {
  Image(int width, int height) : width(width), height(height), pixels(static_cast<std::size_t>(width) * height) {}
  Rgb& at(int x, int y) { return pixels[static_cast<std::size_t>(y) * width + x]; }
  const Rgb& at(int x, int y) const { return pixels[static_cast<std::size_t>(y) * width + x]; }
  int width, height;
  std::vector<Rgb> pixels;  // row-major, top row first, white by default
};

// 8-bit RGB PNG; uncompressed (stored) deflate blocks keep the writer tiny, the file is about 3 bytes per pixel.
void write_png(std::ostream& out, const Image& image);

std::uint32_t crc32(const std::uint8_t* data, std::size_t size, std::uint32_t crc = 0);

}  // namespace vepro::cases
