// A deliberately naive second implementation of the ΔY10 contract (bit strings, binomial differences) for the tests.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace vepro::dy10::reference {

__extension__ typedef __int128 int128;
__extension__ typedef unsigned __int128 uint128;

// The four fields as '0'/'1' strings, before padding.
struct Fields {
  std::string lf, af, sf, zf;
};

inline std::string binary(uint128 v) {
  std::string s;
  for (; v != 0; v >>= 1) s.insert(s.begin(), static_cast<char>('0' + static_cast<int>(v & 1)));
  return s;
}

// (∇^j y)[k] straight from the binomial sum, in 128 bits.
inline int128 backward_difference(const std::vector<int64_t>& y, int j, std::size_t k) {
  int128 sum = 0, binomial = 1;
  for (int i = 0; i <= j; ++i) {
    sum += (i % 2 ? -binomial : binomial) * y[k - i];
    binomial = binomial * (j - i) / (i + 1);
  }
  return sum;
}

inline Fields fields(const std::vector<int128>& d) {
  Fields f;
  char lf_bit = '1';
  auto item = [&](const std::string& amplitude) {
    f.af += amplitude;
    f.lf += std::string(amplitude.size(), lf_bit);
    lf_bit = lf_bit == '1' ? '0' : '1';
  };
  for (std::size_t i = 0; i < d.size();) {
    if (d[i] != 0) {
      item(binary(d[i] < 0 ? -d[i] : d[i]));
      f.sf += d[i] < 0 ? '1' : '0';
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < d.size() && d[j] == 0) ++j;
    const std::size_t zeros = j - i;
    if (zeros == 1) {
      item("0");
    } else {
      const std::string count = binary(zeros);  // ceil(log2(Nz+1)) bits
      item(std::string(count.size(), '0'));
      f.zf += count;
    }
    i = j;
  }
  return f;
}

inline void pack(const std::string& bits, char pad, std::vector<uint32_t>& out) {
  std::string padded = bits;
  while (padded.size() % 32 != 0) padded += pad;
  for (std::size_t w = 0; w < padded.size(); w += 32) out.push_back(static_cast<uint32_t>(std::stoul(padded.substr(w, 32), nullptr, 2)));
}

// The image of Fig. 6-4 from its parts.
inline std::vector<uint32_t> image(int order, uint32_t length, const std::vector<int32_t>& ic, const Fields& f) {
  std::vector<uint32_t> lf, af, sf, zf;
  const char lf_pad = f.lf.empty() || f.lf.back() == '0' ? '1' : '0';
  pack(f.lf, lf_pad, lf);
  pack(f.af, '0', af);
  pack(f.sf, '0', sf);
  pack(f.zf, '0', zf);
  std::vector<uint32_t> out{static_cast<uint32_t>(order) << 28 | length, static_cast<uint32_t>(lf.size()),
                            static_cast<uint32_t>(3 + ic.size() + lf.size() + af.size() + sf.size())};
  for (int32_t v : ic) out.push_back(static_cast<uint32_t>(v));
  for (const auto* field : {&lf, &af, &sf, &zf}) out.insert(out.end(), field->begin(), field->end());
  return out;
}

// The whole contract; throws std::range_error where the format refuses the input.
inline std::vector<uint32_t> encode(const std::vector<int64_t>& y, int order) {
  std::vector<int32_t> ic(order, 0);
  for (int j = 0; j < order && static_cast<std::size_t>(j) < y.size(); ++j) {
    const int128 v = backward_difference(y, j, j);
    if (v < INT32_MIN || v > INT32_MAX) throw std::range_error("IC does not fit int32");
    ic[j] = static_cast<int32_t>(v);
  }
  // Every difference a 64-bit accumulator will hold must fit.
  for (std::size_t k = 0; k < y.size(); ++k)
    for (int j = 0; j <= order && static_cast<std::size_t>(j) <= k; ++j) {
      const int128 v = backward_difference(y, j, k);
      if (v < INT64_MIN || v > INT64_MAX) throw std::range_error("difference overflows int64");
    }
  std::vector<int128> d;
  for (std::size_t k = order; k < y.size(); ++k) d.push_back(backward_difference(y, order, k));
  return image(order, static_cast<uint32_t>(y.size()), ic, fields(d));
}

}  // namespace vepro::dy10::reference
