// Statistics of one ΔY10 image for `vepro dy10 info`: header, field sizes and the order-0 entropy of D.
#include "dy10.h"
#include "image.h"

#include <algorithm>
#include <cmath>

namespace vepro::dy10 {
namespace {

int bytes_for(int64_t v) {
  for (int bytes = 1; bytes < 8; ++bytes) {
    const int64_t limit = int64_t{1} << (8 * bytes - 1);
    if (v >= -limit && v < limit) return bytes;
  }
  return 8;
}

// H = -sum p log2 p over the distinct values of D.
double entropy(std::vector<int64_t> values) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  double h = 0;
  const double total = static_cast<double>(values.size());
  for (std::size_t i = 0; i < values.size();) {
    std::size_t j = i;
    while (j < values.size() && values[j] == values[i]) ++j;
    const double p = static_cast<double>(j - i) / total;
    h -= p * std::log2(p);
    i = j;
  }
  return h;
}

}  // namespace

ImageInfo image_info(std::span<const uint32_t> words) {
  const detail::Layout layout = detail::parse_header(words);
  detail::State state;
  const std::vector<int64_t> samples = detail::decode_all(layout, state);

  ImageInfo info;
  info.total_words = detail::finish(layout, state);
  info.order = layout.order;
  info.samples = layout.samples;
  info.lf_words = layout.lf_words;
  info.zf_index = layout.zf_index;
  info.ic.assign(layout.ic.begin(), layout.ic.begin() + layout.order);
  info.items = state.items;
  info.lf_bits = state.item_bit;
  info.sf_bits = state.sf_bit;
  info.zf_bits = state.zf_bit;
  info.sf_words = layout.sf_words();
  info.zf_words = info.total_words - layout.zf_index;

  const std::vector<int64_t> d = differences(samples, layout.order);
  info.differences = d.size();
  for (std::size_t i = 0; i < d.size();) {
    std::size_t j = i;
    while (j < d.size() && d[j] == 0) ++j;
    if (j - i >= 2) ++info.zero_runs;
    i = j == i ? i + 1 : j;
  }
  info.entropy_bits = entropy(d);
  for (int64_t y : samples) info.min_sample_bytes = std::max(info.min_sample_bytes, bytes_for(y));
  return info;
}

}  // namespace vepro::dy10
