// Inputs the fuzz target (fuzz/amobs/fuzz_offset.cpp) once failed on, decoded as it does, kept in its band.
#include "amobs/amobs.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

namespace vepro::amobs {
namespace {

struct FuzzCase {
  std::vector<Polyline> sets;
  double radius;
};

// The fuzz target's decoding: byte 0 the radius in steps of 37 counts, byte 1 the open-set bits, then 3-byte
// points (x 12 bits, y 8 bits × 16), a top nibble 0xF starting a new set.
FuzzCase decode(const std::string& hex) {
  std::vector<std::uint8_t> data;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2) data.push_back(static_cast<std::uint8_t>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  FuzzCase c{std::vector<Polyline>(1), static_cast<std::int8_t>(data[0]) * 37.0};
  for (std::size_t i = 2; i + 3 <= data.size() && c.sets.size() <= 8; i += 3) {
    if ((data[i] & 0xF0) == 0xF0 && !c.sets.back().points.empty()) c.sets.emplace_back();
    c.sets.back().points.push_back({static_cast<double>((data[i] & 0x0F) << 8 | data[i + 1]), data[i + 2] * 16.0});
  }
  for (std::size_t s = 0; s < c.sets.size(); ++s) c.sets[s].closed = !(data[1] >> s & 1);
  return c;
}

// The fuzz target's band at ε = 1 (docs/amobs.md, "Output").
void expect_fuzz_band(const std::string& hex) {
  const FuzzCase c = decode(hex);
  const Accuracy a = accuracy(c.sets, offset(c.sets, c.radius), c.radius);
  EXPECT_GE(a.min, -1.76) << "r = " << c.radius;
  EXPECT_LE(a.max, 0.76) << "r = " << c.radius;
}

TEST(FuzzRegression, SelfCrossingOpenPathNextToQuadrilateral) {
  expect_fuzz_band(
      "ffd5371b005c01a47e7319614e6d824ebc4f3f70e98ffe7758deecf13ed64497d913b52a9c4315d1847caffcf2ace5782cf03db120791d96f86a");
}

}  // namespace
}  // namespace vepro::amobs
