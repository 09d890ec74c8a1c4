// ΔY10 compression table: image size by order against zstd -19 and xz -9 of the same differences, and the entropy bound.
#include "dy10/dy10.h"
#include "project_cases.h"
#include "trajectories.h"

#include <fmt/format.h>
#include <lzma.h>
#include <zstd.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace {

using namespace vepro::dy10;

// D as little-endian int32 when every value fits, else int64: the byte stream the general compressors get.
std::vector<uint8_t> raw_bytes(const std::vector<int64_t>& d) {
  const bool narrow = std::all_of(d.begin(), d.end(), [](int64_t v) { return v >= INT32_MIN && v <= INT32_MAX; });
  const int width = narrow ? 4 : 8;
  std::vector<uint8_t> bytes;
  bytes.reserve(d.size() * width);
  for (int64_t v : d)
    for (int b = 0; b < width; ++b) bytes.push_back(static_cast<uint8_t>(static_cast<uint64_t>(v) >> (8 * b)));
  return bytes;
}

std::size_t zstd_size(const std::vector<uint8_t>& bytes) {
  std::vector<char> out(ZSTD_compressBound(bytes.size()));
  const std::size_t size = ZSTD_compress(out.data(), out.size(), bytes.data(), bytes.size(), 19);
  if (ZSTD_isError(size)) throw std::runtime_error(ZSTD_getErrorName(size));
  return size;
}

std::size_t xz_size(const std::vector<uint8_t>& bytes) {
  std::vector<uint8_t> out(lzma_stream_buffer_bound(bytes.size()));
  std::size_t size = 0;
  if (lzma_easy_buffer_encode(9, LZMA_CHECK_NONE, nullptr, bytes.data(), bytes.size(), out.data(), &size,
                              out.size()) != LZMA_OK)
    throw std::runtime_error("xz failed");
  return size;
}

double entropy_bytes(const std::vector<int64_t>& d) {
  std::map<int64_t, uint64_t> counts;
  for (int64_t v : d) ++counts[v];
  double bits = 0;
  for (const auto& [value, count] : counts)
    bits -= static_cast<double>(count) * std::log2(static_cast<double>(count) / static_cast<double>(d.size()));
  return bits / 8;
}

}  // namespace

int main() try {
  constexpr int kShownOrders = 5;  // 0..4; higher orders only grow on these data
  std::vector<vepro::dy10::bench::Trajectory> all = vepro::dy10::bench::project_cases(VEPRO_CASES_DRAWINGS);
  for (auto& t : vepro::dy10::bench::all_trajectories(60)) all.push_back(std::move(t));
  fmt::print("Sizes in bytes, summed over each trajectory's axes (the cases' base curves; 60 s of each synthetic\n"
             "trajectory); raw = int32 samples.\n");
  fmt::print("zstd -19, xz -9 and the order-0 entropy bound H(D)*|D| are taken on D at the order ΔY10 picks (n*).\n\n");
  fmt::print("| trajectory | samples | raw int32 |");
  for (int n = 0; n < kShownOrders; ++n) fmt::print(" ΔY10 n={} |", n);
  fmt::print(" n* | ΔY10 n* | ratio | zstd -19 | xz -9 | entropy bound |\n|---|---|---|");
  for (int n = 0; n < kShownOrders; ++n) fmt::print("---|");
  fmt::print("---|---|---|---|---|---|\n");

  for (const auto& t : all) {
    uint64_t samples = 0;
    std::array<uint64_t, kShownOrders> by_order{};
    uint64_t best_total = 0, zstd_total = 0, xz_total = 0;
    double bound = 0;
    std::map<int, int> chosen;
    for (const auto& axis : t.axes) {
      samples += axis.size();
      const auto words = image_words_by_order(axis);
      for (int n = 0; n < kShownOrders; ++n) by_order[n] += words[n] ? *words[n] * 4 : 0;
      const std::vector<uint32_t> image = encode_auto(axis);
      const int order = static_cast<int>(image[0] >> 28);
      ++chosen[order];
      best_total += image.size() * 4;
      const std::vector<int64_t> d = differences(axis, order);
      const std::vector<uint8_t> bytes = raw_bytes(d);
      zstd_total += zstd_size(bytes);
      xz_total += xz_size(bytes);
      bound += entropy_bytes(d);
    }
    std::string orders;
    for (const auto& [n, count] : chosen) {
      if (!orders.empty()) orders += '/';
      orders += std::to_string(n);
    }
    fmt::print("| {} | {} | {} |", t.name, samples, samples * 4);
    for (uint64_t size : by_order) fmt::print(" {} |", size);
    fmt::print(" {} | {} | {:.2f}% | {} | {} | {:.0f} |\n", orders, best_total, 100.0 * best_total / (samples * 4.0),
               zstd_total, xz_total, bound);
  }
} catch (const std::exception& e) {
  fmt::print(stderr, "bench_dy10_compression: error: {}\n", e.what());
  return 1;
}
