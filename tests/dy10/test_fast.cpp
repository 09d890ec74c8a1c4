// The fast ΔY10 decoder against the reference decoder: random streams at every order, corrupt and truncated
// images, accumulator overflow; same samples, same state after every call, same error messages.
#include "fast_vs_reference.h"
#include "reference.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>

namespace vepro::dy10 {
namespace {

using testing::difference;

constexpr uint32_t kChunks[] = {1, 7, 64, 1000, 4096, std::numeric_limits<uint32_t>::max()};

// D streams of the shapes the table takes and the ones it hands on: dense small values with short runs (the
// cases' D), the period-8 pattern of a constant feed at 16 kHz, long runs and values of up to 64 bits.
std::vector<int64_t> random_d(std::mt19937_64& rng, std::size_t length, int shape) {
  std::vector<int64_t> d;
  std::uniform_int_distribution<int> percent(0, 99);
  while (d.size() < length) {
    const int p = percent(rng);
    switch (shape) {
      case 0:  // dense: mostly +-1, lone zeros, runs of 2..15, a few 2..15
        if (p < 55) d.push_back((rng() & 1) ? 1 : -1);
        else if (p < 65) d.push_back(0);
        else if (p < 90) d.insert(d.end(), 2 + rng() % 14, 0);
        else d.push_back(static_cast<int64_t>(rng() % 29) - 14);
        break;
      case 1:  // the constant feed at 16 kHz
        d.insert(d.end(), {1, -1, 0, 0, 0, 0, 0, 0});
        break;
      default:  // anything: long runs, long values, extremes
        if (p < 30) d.push_back(static_cast<int64_t>(rng() % 31) - 15);
        else if (p < 45) d.insert(d.end(), 1 + rng() % 300, 0);
        else if (p < 60) d.push_back(static_cast<int64_t>(rng()) >> (rng() % 64));
        else if (p < 62) d.push_back(std::numeric_limits<int64_t>::min());
        else d.push_back(static_cast<int64_t>(rng() % 7) - 3);
        break;
    }
  }
  d.resize(length);
  return d;
}

// An image of D at `order` with the given ICs, built by the naive reference encoder (no bounds: the
// accumulators may overflow, which decoding must then report).
std::vector<uint32_t> image_of(const std::vector<int64_t>& d, int order, std::vector<int32_t> ic, uint32_t samples) {
  std::vector<reference::int128> wide(d.begin(), d.end());
  ic.resize(order, 0);
  return reference::image(order, samples, ic, reference::fields(wide));
}

TEST(Dy10Fast, RandomStreamsAtEveryOrderMatchTheReference) {
  std::mt19937_64 rng(20261225);
  int accepted = 0;
  for (int order = 0; order <= kMaxOrder; ++order)
    for (int shape = 0; shape < 3; ++shape)
      for (std::size_t length : {0u, 1u, 5u, 40u, 700u, 5000u}) {
        const std::vector<int64_t> d = random_d(rng, length, shape);
        std::vector<int32_t> ic;
        for (int j = 0; j < order; ++j) ic.push_back(static_cast<int32_t>(rng() % 2001) - 1000);
        const auto samples = static_cast<uint32_t>(length + order);
        const std::vector<uint32_t> image = image_of(d, order, ic, samples);
        for (uint32_t chunk : kChunks) {
          const std::string diff = difference(image, chunk);
          EXPECT_EQ(diff, "") << "order " << order << " shape " << shape << " length " << length << " chunk " << chunk;
        }
        accepted += !testing::run_core(detail::decode_samples, image, 4096).error;
      }
  // Most of them are valid images (the shape-2 extremes at high orders overflow): both paths are exercised.
  EXPECT_GT(accepted, 150);
}

TEST(Dy10Fast, EncodedTrajectoriesDecodeToTheirSamples) {
  std::mt19937_64 rng(7);
  for (int order = 0; order <= 4; ++order) {
    std::vector<int64_t> y;
    int64_t v = 0, slope = 0, curve = 0;
    for (int k = 0; k < 20000; ++k) {
      if (rng() % 50 == 0) curve = static_cast<int64_t>(rng() % 5) - 2;
      slope += curve;
      v += slope / 4;
      y.push_back(v);
    }
    const std::vector<uint32_t> image = encode(y, order);
    EXPECT_EQ(decode(image).samples, y) << order;
    EXPECT_EQ(testing::run_core(detail::reference_decode_samples, image, 333).samples, y) << order;
    EXPECT_EQ(difference(image, 333), "") << order;
  }
}

TEST(Dy10Fast, CorruptAndTruncatedImagesGiveTheSameErrors) {
  std::mt19937_64 rng(99);
  int errors = 0, cases = 0;
  for (int shape = 0; shape < 3; ++shape)
    for (int order : {0, 1, 2, 3, 7}) {
      const std::vector<int64_t> d = random_d(rng, 400, shape);
      const std::vector<uint32_t> image = image_of(d, order, std::vector<int32_t>(order, 3), 400 + order);
      // Every single-bit flip of the image, and every truncation.
      for (std::size_t bit = 0; bit < image.size() * 32; ++bit) {
        std::vector<uint32_t> bad = image;
        bad[bit / 32] ^= 1u << (31 - bit % 32);
        if (bit / 32 == 0 && (bad[0] & kMaxSamples) > 100000) continue;  // a header claiming 2^27 samples
        const std::string diff = difference(bad, bit % 3 == 0 ? 64 : 4096);
        EXPECT_EQ(diff, "") << "shape " << shape << " order " << order << " bit " << bit;
        errors += testing::run_core(detail::decode_samples, bad, 4096).error.has_value();
        ++cases;
      }
      for (std::size_t size = 0; size < image.size(); ++size) {
        const std::span<const uint32_t> cut(image.data(), size);
        EXPECT_EQ(difference(cut, 4096), "") << "shape " << shape << " order " << order << " size " << size;
      }
      // Random words after a valid header: garbage fields.
      for (int trial = 0; trial < 50; ++trial) {
        std::vector<uint32_t> bad = image;
        for (std::size_t w = 3 + order; w < bad.size(); ++w)
          if (rng() % 4 == 0) bad[w] = static_cast<uint32_t>(rng());
        EXPECT_EQ(difference(bad, 1000), "") << "shape " << shape << " order " << order << " trial " << trial;
      }
    }
  EXPECT_GT(errors, cases / 2);  // most flips are refused, the comparison covers the error paths
}

TEST(Dy10Fast, AccumulatorOverflowIsReportedAtTheSameSample) {
  // Small D after a huge one: the table takes the small values, the bound test hands the block back.
  for (int order = 2; order <= 4; ++order) {
    std::vector<int64_t> d = {int64_t{1} << 61};
    d.insert(d.end(), 3000, 1);
    const std::vector<uint32_t> image = image_of(d, order, {}, static_cast<uint32_t>(d.size() + order));
    for (uint32_t chunk : kChunks) EXPECT_EQ(difference(image, chunk), "") << order << " " << chunk;
    const auto outcome = testing::run_core(detail::decode_samples, image, 4096);
    ASSERT_TRUE(outcome.error) << order;
    EXPECT_NE(outcome.error->find("overflows the 64-bit accumulators"), std::string::npos) << *outcome.error;
  }
  // Large but valid accumulators: the bound fails, the reference integrates, nothing overflows.
  std::vector<int64_t> y = {0};  // IC[0] = 0, then one jump to 2^62 and small steps
  for (int k = 1; k < 5000; ++k) y.push_back((int64_t{1} << 62) + k + (k % 3));
  const std::vector<uint32_t> image = encode(y, 1);
  EXPECT_EQ(decode(image).samples, y);
  EXPECT_EQ(difference(image, 1000), "");
}

}  // namespace
}  // namespace vepro::dy10
