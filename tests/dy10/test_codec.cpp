// ΔY10 encoder and decoder against the bit-exact contract: Fig. 4-3, a naive reference, bounds and bad images.
#include "dy10/dy10.h"
#include "reference.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>

namespace vepro::dy10 {
namespace {

using ::testing::ElementsAreArray;
using ::testing::HasSubstr;

// One 32-bit word from a bit string written MSB first; spaces are for reading only.
uint32_t bits(std::string s) {
  std::erase(s, ' ');
  EXPECT_EQ(s.size(), 32u);
  return static_cast<uint32_t>(std::stoul(s, nullptr, 2));
}

constexpr int64_t kMax64 = std::numeric_limits<int64_t>::max();
constexpr int64_t kMin64 = std::numeric_limits<int64_t>::min();
constexpr int64_t kMax32 = std::numeric_limits<int32_t>::max();
constexpr int64_t kMin32 = std::numeric_limits<int32_t>::min();

const std::vector<int64_t> kFig43 = {12, -3, 1, -1, 0, 0, 0, -2, 1, 0, -5};

// The four field words of Fig. 4-3 (SPEC-NOTES): 17 LF/AF bits, LF padded with 0 (its last bit is 1).
const std::vector<uint32_t> kFig43Fields = {
    bits("1111 00 1 0 11 00 1 0 111  000000000000000"),  // LF
    bits("1100 11 1 1 00 10 1 0 101  000000000000000"),  // AF
    bits("0101101 0000000000000000000000000"),           // SF
    bits("11 000000000000000000000000000000"),           // ZF
};

// y from the ICs and D by running the accumulators, written out independently of the decoder.
std::vector<int64_t> integrate(std::vector<int64_t> ic, const std::vector<int64_t>& d) {
  std::vector<int64_t> y;
  std::vector<int64_t> acc;
  for (std::size_t k = 0; k < ic.size(); ++k) {
    acc.push_back(ic[k]);
    for (std::size_t j = k; j-- > 0;) acc[j] += acc[j + 1];
    y.push_back(acc[0]);
  }
  for (int64_t v : d) {
    if (acc.empty()) {
      y.push_back(v);
      continue;
    }
    acc.back() += v;
    for (std::size_t j = acc.size() - 1; j-- > 0;) acc[j] += acc[j + 1];
    y.push_back(acc[0]);
  }
  return y;
}

std::string error_of(std::span<const uint32_t> words) {
  try {
    decode(words);
  } catch (const Error& e) {
    return e.what();
  }
  return "accepted";
}

TEST(Dy10Fig43, OrderZeroImageIsBitExact) {
  std::vector<uint32_t> expected = {11, 1, 6};
  expected.insert(expected.end(), kFig43Fields.begin(), kFig43Fields.end());
  EXPECT_THAT(encode(kFig43, 0), ElementsAreArray(expected));
  EXPECT_THAT(decode(expected).samples, ElementsAreArray(kFig43));
}

TEST(Dy10Fig43, OrderTwoImageCarriesTheIcs) {
  const std::vector<int64_t> y = integrate({100, -7}, kFig43);
  ASSERT_EQ(y.size(), 13u);
  std::vector<uint32_t> expected = {2u << 28 | 13, 1, 8, 100, static_cast<uint32_t>(-7)};
  expected.insert(expected.end(), kFig43Fields.begin(), kFig43Fields.end());
  EXPECT_THAT(encode(y, 2), ElementsAreArray(expected));
  EXPECT_THAT(decode(expected).samples, ElementsAreArray(y));
  EXPECT_EQ(decode(expected).words_used, expected.size());
}

TEST(Dy10Fig43, LfPaddingIsTheComplementOfItsLastBit) {
  // D = 3, 1: LF "11" then "0", the last item's bits are 0, so the padding is 1s.
  const std::vector<uint32_t> image = encode(std::vector<int64_t>{3, 1}, 0);
  EXPECT_THAT(image, ElementsAreArray({2u, 1u, 6u, bits("110 11111111111111111111111111111"),
                                       bits("111 00000000000000000000000000000"), bits("00 000000000000000000000000000000")}));
}

TEST(Dy10Images, ShortSequencesKeepZeroIcsAndNoFields) {
  EXPECT_THAT(encode(std::vector<int64_t>{}, 0), ElementsAreArray({0u, 0u, 3u}));
  EXPECT_THAT(encode(std::vector<int64_t>{}, 5), ElementsAreArray({5u << 28, 0u, 8u, 0u, 0u, 0u, 0u, 0u}));
  EXPECT_THAT(encode(std::vector<int64_t>{5, 9}, 4), ElementsAreArray({4u << 28 | 2, 0u, 7u, 5u, 4u, 0u, 0u}));
  // L = n: the ICs hold everything, D is empty.
  EXPECT_THAT(encode(std::vector<int64_t>{5, 9, 2}, 3),
              ElementsAreArray({3u << 28 | 3, 0u, 6u, 5u, 4u, static_cast<uint32_t>(-11)}));
  for (int n = 0; n <= kMaxOrder; ++n)
    for (std::size_t length = 0; length <= static_cast<std::size_t>(n) + 1; ++length) {
      std::vector<int64_t> y;
      for (std::size_t k = 0; k < length; ++k) y.push_back(static_cast<int64_t>(k * k) - 3);
      EXPECT_THAT(decode(encode(y, n)).samples, ElementsAreArray(y)) << "order " << n << " L " << length;
    }
}

TEST(Dy10Images, ZeroRunsStoreTheirLengthInMinimalBits) {
  for (uint64_t zeros : {1u, 2u, 3u, 4u, 7u, 8u, 15u, 16u, 31u, 32u, 33u, 63u, 64u, 255u, 256u, 1023u, 1024u, 65535u,
                         65536u}) {
    std::vector<int64_t> d = {5};
    d.insert(d.end(), zeros, 0);
    d.push_back(-6);
    const std::vector<uint32_t> image = encode(d, 0);
    EXPECT_EQ(image, reference::encode(d, 0)) << zeros << " zeros";
    EXPECT_THAT(decode(image).samples, ElementsAreArray(d)) << zeros << " zeros";
    // A run of 2^k - 1 zeros takes k bits, 2^k takes k + 1; a lone zero takes one AF/LF bit and no ZF.
    const int k = std::bit_width(zeros);
    const uint32_t lf_bits = 3 + (zeros == 1 ? 1 : k) + 3;
    EXPECT_EQ(image[1], (lf_bits + 31) / 32) << zeros;
    EXPECT_EQ(image.size() - image[2], zeros == 1 ? 0u : (k + 31u) / 32u) << zeros;
    if (zeros >= 2) {
      EXPECT_EQ(image[image[2]] >> (32 - k), zeros);
    }
  }
}

// Values that stress every bound: zero runs, the int32 and int64 limits, and random sizes around them.
std::vector<int64_t> random_sequence(std::mt19937_64& rng, std::size_t length, int order) {
  std::vector<int64_t> y(length);
  std::uniform_int_distribution<int> kind(0, 9);
  int64_t v = 0, slope = 0;
  for (std::size_t k = 0; k < length; ++k) {
    switch (kind(rng)) {
      case 0: v = static_cast<int64_t>(rng()) >> (rng() % 64); break;
      case 1: v = (rng() & 1) ? kMax32 : kMin32; break;
      case 2: slope = static_cast<int64_t>(rng() % 7) - 3; break;
      case 3: v = order == 0 ? ((rng() & 1) ? kMax64 : kMin64) : v; break;
      default: v = static_cast<int64_t>(static_cast<uint64_t>(v) + static_cast<uint64_t>(slope)); break;  // wraps
    }
    y[k] = v;
  }
  return y;
}

TEST(Dy10Property, EveryOrderMatchesTheReferenceAndRoundTrips) {
  std::mt19937_64 rng(20261213);
  int encoded = 0, refused = 0;
  for (int round = 0; round < 60; ++round)
    for (int n = 0; n <= kMaxOrder; ++n) {
      const std::size_t length = rng() % 3 == 0 ? rng() % 20 : rng() % 300;
      const std::vector<int64_t> y = random_sequence(rng, length, n);
      std::vector<uint32_t> expected;
      bool refuse = false;
      try {
        expected = reference::encode(y, n);
      } catch (const std::range_error&) {
        refuse = true;
      }
      if (refuse) {
        EXPECT_THROW(encode(y, n), Error) << "order " << n;
        ++refused;
        continue;
      }
      const std::vector<uint32_t> image = encode(y, n);
      ASSERT_EQ(image, expected) << "order " << n << " round " << round;
      std::vector<uint32_t> longer = image;
      longer.insert(longer.end(), {0xDEADBEEF, 0, 0xFFFFFFFF});
      const Decoded decoded = decode(longer);
      ASSERT_THAT(decoded.samples, ElementsAreArray(y)) << "order " << n;
      EXPECT_EQ(decoded.words_used, image.size());
      ++encoded;
    }
  EXPECT_GT(encoded, 300);
  EXPECT_GT(refused, 50);
}

TEST(Dy10Property, SmoothTrajectoriesAtLowOrdersMatchTheReference) {
  std::mt19937_64 rng(7);
  for (int n = 0; n <= kMaxOrder; ++n) {
    std::vector<int64_t> y;
    int64_t position = static_cast<int64_t>(rng() % 100000), velocity = 40, acceleration = 0;
    for (int k = 0; k < 2000; ++k) {
      if (k % 250 == 0) acceleration = static_cast<int64_t>(rng() % 3) - 1;
      velocity += acceleration;
      position += velocity;
      y.push_back(position);
    }
    const std::vector<uint32_t> image = encode(y, n);
    EXPECT_EQ(image, reference::encode(y, n)) << "order " << n;
    EXPECT_THAT(decode(image).samples, ElementsAreArray(y)) << "order " << n;
  }
}

// Zero runs of D of the lengths where the run-length field changes size (1, 2, 3, 2^k - 1, 2^k), at every
// order: y is a non-zero sample s followed by n + z zeros, again and again, and ∇^n y is then s times the n + 1
// binomial coefficients (never 0) followed by exactly z zeros.
TEST(Dy10Property, ZeroRunsOfEveryLengthAtEveryOrder) {
  const std::vector<uint32_t> runs = {1, 2, 3, 4, 7, 8, 15, 16, 31, 32, 255, 256, 1023, 1024};
  for (int n = 0; n <= kMaxOrder; ++n) {
    std::vector<int64_t> y;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      y.push_back((i % 2 ? -1 : 1) * (int64_t{1} << (i % 5)));
      y.insert(y.end(), static_cast<std::size_t>(n) + runs[i], 0);
    }
    const std::vector<int64_t> d = differences(y, n);
    std::vector<uint32_t> found;
    for (std::size_t k = 0; k < d.size(); ++k) {
      if (d[k] != 0) continue;
      const std::size_t start = k;
      while (k < d.size() && d[k] == 0) ++k;
      found.push_back(static_cast<uint32_t>(k - start));
    }
    for (uint32_t run : runs)
      EXPECT_NE(std::find(found.begin(), found.end(), run), found.end()) << "order " << n << " run " << run;
    const std::vector<uint32_t> image = encode(y, n);
    EXPECT_EQ(image, reference::encode(y, n)) << "order " << n;
    EXPECT_THAT(decode(image).samples, ElementsAreArray(y)) << "order " << n;
  }
}

// Long images of small differences go through the decoder's table-driven fast path; a flipped bit anywhere,
// a truncation or a header that lies about L must be refused there exactly as on the general path: the
// decoder either refuses or returns samples that re-encode to exactly the image's words.
TEST(Dy10Refuses, CorruptionInLongImagesNeverPassesSilently) {
  std::mt19937_64 rng(4242);
  int refused = 0;
  auto check = [&](const std::vector<uint32_t>& image) {
    try {
      const Decoded decoded = decode(image);
      EXPECT_EQ(encode(decoded.samples, static_cast<int>(image[0] >> 28)),
                std::vector<uint32_t>(image.begin(), image.begin() + decoded.words_used));
    } catch (const Error&) {
      ++refused;
    }
  };
  for (int round = 0; round < 400; ++round) {
    const int n = 1 + static_cast<int>(rng() % 3);
    std::vector<int64_t> y;
    const double radius = 1e5 + static_cast<double>(rng() % 400000), step = 1e-3 * (1 + rng() % 20);
    for (int k = 0; k < 3000; ++k) y.push_back(std::llround(radius * std::cos(step * k)));
    const std::vector<uint32_t> valid = encode(y, n);
    ASSERT_THAT(decode(valid).samples, ElementsAreArray(y));
    std::vector<uint32_t> image = valid;
    image[rng() % image.size()] ^= uint32_t{1} << (rng() % 32);
    check(image);
    check(std::vector<uint32_t>(valid.begin(), valid.begin() + static_cast<std::ptrdiff_t>(rng() % valid.size())));
    image = valid;
    image[0] += rng() % 2 ? 1 : -1;  // L one more or one less
    check(image);
  }
  EXPECT_GT(refused, 900);
}

TEST(Dy10Bounds, ExtremeValuesWhereTheOrderAllowsThem) {
  const std::vector<int64_t> extremes = {kMax64, kMin64, 0, kMin64, kMax64, -1, 1};
  EXPECT_THAT(decode(encode(extremes, 0)).samples, ElementsAreArray(extremes));
  EXPECT_THROW(encode(extremes, 1), Error);  // IC[0] = 2^63-1 is not an int32
  const std::vector<int64_t> wide = {kMax32, kMin32, kMax32, kMin32};
  EXPECT_THAT(decode(encode(wide, 1)).samples, ElementsAreArray(wide));
  EXPECT_THROW(encode(wide, 2), Error);  // IC[1] = -2^32 + 1
  // Order 1 with the largest steps an int64 difference holds: D = -(2^63 - 1) - ... stays in range.
  const std::vector<int64_t> steps = {0, kMax64, 0, kMin64 + 1};
  EXPECT_THAT(decode(encode(steps, 1)).samples, ElementsAreArray(steps));
  EXPECT_THROW(encode(std::vector<int64_t>{0, kMin64, kMax64}, 1), Error);  // 2^64 - 1 overflows
  EXPECT_THROW(encode(kFig43, 16), Error);
  EXPECT_THROW(encode(kFig43, -1), Error);
}

TEST(Dy10Bounds, TooManySamplesAreRefused) {
  // Default-initialised: the encoder refuses on the length before it touches a sample.
  const std::size_t too_many = std::size_t{kMaxSamples} + 1;
  const std::unique_ptr<int64_t[]> samples(new int64_t[too_many]);
  EXPECT_THROW(encode(std::span<const int64_t>(samples.get(), too_many), 0), Error);
  EXPECT_THROW(encode_auto(std::span<const int64_t>(samples.get(), too_many)), Error);
}

TEST(Dy10Auto, PicksTheSmallestImageAndReportsEverySize) {
  std::vector<int64_t> ramp;
  for (int64_t k = 0; k < 5000; ++k) ramp.push_back(k * k / 16);
  const auto sizes = image_words_by_order(ramp);
  std::optional<uint64_t> best;
  for (int n = 0; n <= kMaxOrder; ++n) {
    ASSERT_TRUE(sizes[n].has_value()) << n;
    EXPECT_EQ(*sizes[n], encode(ramp, n).size()) << n;
    if (!best || *sizes[n] < *best) best = sizes[n];
  }
  const std::vector<uint32_t> chosen = encode_auto(ramp);
  EXPECT_EQ(chosen.size(), *best);
  EXPECT_EQ(chosen[0] >> 28, 2u);  // a quadratic is constant at order 2
  EXPECT_THAT(decode(chosen).samples, ElementsAreArray(ramp));

  const auto refused = image_words_by_order(std::vector<int64_t>{kMax64, kMin64});
  EXPECT_TRUE(refused[0].has_value());
  for (int n = 1; n <= kMaxOrder; ++n) EXPECT_FALSE(refused[n].has_value()) << n;
}

// --- images that lie --------------------------------------------------------------------------------------

std::vector<uint32_t> fig43_image() { return encode(kFig43, 0); }  // {11, 1, 6, LF, AF, SF, ZF}

TEST(Dy10Refuses, TruncatedImages) {
  const std::vector<uint32_t> image = fig43_image();
  for (std::size_t size = 0; size < image.size(); ++size)
    EXPECT_THROW(decode(std::span(image).first(size)), Error) << size << " words";
  EXPECT_THAT(error_of(std::vector<uint32_t>{0, 0}), HasSubstr("header needs 3 words"));
  EXPECT_THAT(error_of(std::vector<uint32_t>{3u << 28 | 5, 0, 6, 1}), HasSubstr("IC words"));
  EXPECT_THAT(error_of(std::span(image).first(6)), HasSubstr("ZF"));
}

TEST(Dy10Refuses, HeadersThatClaimTooMuch) {
  std::vector<uint32_t> image = fig43_image();
  image[1] = 1000;
  EXPECT_THAT(error_of(image), HasSubstr("word 1: 1000 LF words"));
  image = fig43_image();
  image[2] = 50;
  EXPECT_THAT(error_of(image), HasSubstr("ZF index 50 points past"));
  image[2] = 4;
  EXPECT_THAT(error_of(image), HasSubstr("points before the end of LF/AF"));
  image = fig43_image();
  image[0] = 10;  // one fewer: the last item is left over in LF
  EXPECT_THAT(error_of(image), HasSubstr("word 3 bit 14 (LF): the 18 padding bits must all be 1"));
  image[0] = 12;  // one more: the LF padding reads as a zero-run item whose ZF bits are not there
  EXPECT_THAT(error_of(image), HasSubstr("(ZF): 15-bit run length 0 has a leading 0"));
  image = {3, 1, 6, bits("1 0 1 11111111111111111111111111111"), bits("1 0 1 00000000000000000000000000000"), 0};
  image[0] = 4;
  EXPECT_THAT(error_of(image), HasSubstr("LF ends after 3 items, 3 of the 4 samples"));
  EXPECT_THAT(error_of(std::vector<uint32_t>{2u << 28 | 1, 0, 5, 7, 1}), HasSubstr("IC[1]): must be 0"));
}

TEST(Dy10Refuses, CountsThatDisagreeWithTheData) {
  // LF/AF one word longer than the items need (the extra words present).
  std::vector<uint32_t> image = {11, 2, 8, kFig43Fields[0], 0, kFig43Fields[1], 0, kFig43Fields[2], kFig43Fields[3]};
  EXPECT_THAT(error_of(image), HasSubstr("LF/AF claim 2 words"));
  // SF given an extra word.
  image = {11, 1, 7, kFig43Fields[0], kFig43Fields[1], kFig43Fields[2], 0, kFig43Fields[3]};
  EXPECT_THAT(error_of(image), HasSubstr("SF runs from word 5"));
  // SF missing: seven signs, no SF word.
  image = {11, 1, 5, kFig43Fields[0], kFig43Fields[1], kFig43Fields[3]};
  EXPECT_THAT(error_of(image), HasSubstr("more non-zero values than SF bits"));
}

TEST(Dy10Refuses, GarbageInPaddingAndFields) {
  std::vector<uint32_t> image = fig43_image();
  image[3] |= 1;  // LF padding must be 0 after a last item of 1s
  EXPECT_THAT(error_of(image), HasSubstr("(LF)"));
  image = fig43_image();
  image[4] |= 1;
  EXPECT_THAT(error_of(image), HasSubstr("(AF): the 15 padding bits must all be 0"));
  image = fig43_image();
  image[5] |= 1;
  EXPECT_THAT(error_of(image), HasSubstr("(SF): the 25 padding bits must all be 0"));
  image = fig43_image();
  image[6] |= 1;
  EXPECT_THAT(error_of(image), HasSubstr("(ZF): the 30 padding bits must all be 0"));
  image = fig43_image();
  image[6] = bits("01 000000000000000000000000000000");  // run length 1 in two bits: not minimal
  EXPECT_THAT(error_of(image), HasSubstr("word 6 bit 0 (ZF): 2-bit run length 1 has a leading 0"));
  image = fig43_image();
  image[4] = bits("0100 11 1 1 00 10 1 0 101  000000000000000");  // 12 written as 0100
  EXPECT_THAT(error_of(image), HasSubstr("word 4 bit 0 (AF): 4-bit amplitude 4 has a leading 0"));
}

TEST(Dy10Refuses, FirstItemOfZeros) {
  std::vector<uint32_t> image = fig43_image();
  image[3] = ~image[3];  // every LF bit inverted, padding included
  EXPECT_THAT(error_of(image), HasSubstr("word 3 bit 0 (LF): the first item's bits must be 1"));
}

TEST(Dy10Refuses, NonMaximalZeroRuns) {
  // Two lone zeros in a row: "0" "0" instead of one run of 2.
  const std::vector<uint32_t> image = {2, 1, 6, bits("10 111111111111111111111111111111"),
                                       bits("00 000000000000000000000000000000"), 0};
  EXPECT_THAT(error_of(image), HasSubstr("word 4 bit 1 (AF): a zero item follows a zero item"));
  // A run longer than the samples left.
  const std::vector<uint32_t> overrun = {2, 1, 5, bits("11 000000000000000000000000000000"), 0,
                                         bits("11 000000000000000000000000000000")};
  EXPECT_THAT(error_of(overrun), HasSubstr("run of 3 zeros at sample 0 overruns the 2 samples"));
}

TEST(Dy10Refuses, ValuesBeyondSixtyFourBits) {
  // A 65-bit item.
  std::vector<uint32_t> image = {1, 3, 10, 0xFFFFFFFF, 0xFFFFFFFF, bits("1 0000000000000000000000000000000"),
                                 0x80000000, 0, 0, 0};
  EXPECT_THAT(error_of(image), HasSubstr("item longer than 64 bits"));
  // +2^63 does not fit int64 (-2^63 does).
  // A 64-bit item fills LF exactly: no padding, the field's end closes it.
  image = {1, 2, 8, 0xFFFFFFFF, 0xFFFFFFFF, 0x80000000, 0, 0};
  EXPECT_THAT(error_of(image), HasSubstr("2^63 is only valid with a negative sign"));
  image.back() = 0x80000000;
  EXPECT_THAT(decode(image).samples, ElementsAreArray({kMin64}));
  // Order 1 from IC 2^31 - 1 with D = 2^63 - 1 overflows the accumulator at sample 1.
  const std::vector<uint32_t> overflow = {1u << 28 | 2, 2, 9, static_cast<uint32_t>(kMax32), 0xFFFFFFFF,
                                          0xFFFFFFFE, 0xFFFFFFFF, 0xFFFFFFFE, 0};
  EXPECT_THAT(error_of(overflow), HasSubstr("sample 1: the value overflows"));
}

TEST(Dy10Refuses, RandomCorruptionNeverPassesSilently) {
  // Flip one bit anywhere in valid images: the decoder either refuses or decodes an image that re-encodes to
  // exactly those words (flips in ICs, or a flip that happens to make another valid image).
  std::mt19937_64 rng(99);
  for (int round = 0; round < 300; ++round) {
    const int n = static_cast<int>(rng() % 4);
    std::vector<int64_t> y = random_sequence(rng, 1 + rng() % 60, 0);
    for (auto& v : y) v = v % 1000;
    std::vector<uint32_t> image = encode(y, n);
    image[rng() % image.size()] ^= uint32_t{1} << (rng() % 32);
    try {
      const Decoded decoded = decode(image);
      EXPECT_EQ(encode(decoded.samples, static_cast<int>(image[0] >> 28)),
                std::vector<uint32_t>(image.begin(), image.begin() + decoded.words_used));
    } catch (const Error&) {
    }
  }
}

}  // namespace
}  // namespace vepro::dy10
