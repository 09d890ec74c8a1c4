// ΔY10 speed: encode, decode+integrate, and zstd decoding of the same differenced data, per synthetic trajectory.
#include "dy10/dy10.h"
#include "dy10/image.h"
#include "project_cases.h"
#include "trajectories.h"

#include <benchmark/benchmark.h>
#include <zstd.h>

#include <algorithm>
#include <stdexcept>

namespace {

using namespace vepro::dy10;

struct Case {
  std::string name;
  std::vector<int64_t> samples;
  int order;
  std::vector<uint32_t> image;
  std::vector<int32_t> ic;
  std::vector<char> zstd;  // D as little-endian int32 (int64 when a value does not fit), zstd -19
  std::size_t d_count;
  bool wide;
};

Case make_case(const bench::Trajectory& t) {
  Case c{t.name, t.axes[0], 0, {}, {}, {}, 0, false};
  c.image = encode_auto(c.samples);
  c.order = static_cast<int>(c.image[0] >> 28);
  for (int j = 0; j < c.order; ++j) c.ic.push_back(static_cast<int32_t>(c.image[kHeaderWords + j]));
  const std::vector<int64_t> d = differences(c.samples, c.order);
  const std::vector<int32_t> narrow(d.begin(), d.end());
  c.wide = !std::equal(d.begin(), d.end(), narrow.begin());
  c.d_count = d.size();
  const void* raw = c.wide ? static_cast<const void*>(d.data()) : narrow.data();
  const std::size_t bytes = d.size() * (c.wide ? 8 : 4);
  c.zstd.resize(ZSTD_compressBound(bytes));
  c.zstd.resize(ZSTD_compress(c.zstd.data(), c.zstd.size(), raw, bytes, 19));
  return c;
}

void encode_bench(benchmark::State& state, const Case* c) {
  for (auto _ : state) benchmark::DoNotOptimize(encode(c->samples, c->order));
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(c->samples.size()));
}

// The public decode(): allocates the sample vector each time.
void decode_bench(benchmark::State& state, const Case* c) {
  for (auto _ : state) benchmark::DoNotOptimize(decode(c->image));
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(c->samples.size()));
}

// A decoder core into a reused buffer: the fast one is what decode(), DDY and the cursor run.
template <void (*Core)(const detail::Layout&, detail::State&, int64_t*, uint32_t)>
void decode_into_bench(benchmark::State& state, const Case* c) {
  std::vector<int64_t> out(c->samples.size());
  for (auto _ : state) {
    const detail::Layout layout = detail::parse_header(c->image);
    detail::State s;
    Core(layout, s, out.data(), layout.samples);
    benchmark::DoNotOptimize(detail::finish(layout, s));
    benchmark::ClobberMemory();
  }
  if (out != c->samples) state.SkipWithError("decoded samples differ");
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(c->samples.size()));
}

// zstd decompression of D into a reused buffer, then the same n accumulators.
template <typename Value>
void zstd_bench(benchmark::State& state, const Case* c) {
  std::vector<Value> d(c->d_count);
  std::vector<int64_t> out(c->samples.size());
  for (auto _ : state) {
    ZSTD_decompress(d.data(), d.size() * sizeof(Value), c->zstd.data(), c->zstd.size());
    int64_t acc[kMaxOrder] = {};
    std::size_t k = 0;
    for (; k < static_cast<std::size_t>(c->order) && k < out.size(); ++k) {
      acc[k] = c->ic[k];
      for (std::size_t j = k; j-- > 0;) acc[j] += acc[j + 1];
      out[k] = acc[0];
    }
    for (Value v : d) {
      int64_t carry = v;
      for (int j = c->order - 1; j >= 0; --j) carry = acc[j] += carry;
      out[k++] = carry;
    }
    benchmark::ClobberMemory();
  }
  if (out != c->samples) state.SkipWithError("zstd path decoded samples differ");
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(c->samples.size()));
}

}  // namespace

int main(int argc, char** argv) {
  static std::vector<Case> cases;
  for (const auto& t : bench::project_cases(VEPRO_CASES_DRAWINGS)) cases.push_back(make_case(t));
  for (const auto& t : bench::all_trajectories(60)) cases.push_back(make_case(t));
  for (const Case& c : cases) {
    const std::string tag = c.name + " n=" + std::to_string(c.order);
    benchmark::RegisterBenchmark(("encode/" + tag).c_str(), encode_bench, &c);
    benchmark::RegisterBenchmark(("decode/" + tag).c_str(), decode_bench, &c);
    benchmark::RegisterBenchmark(("decode_into/" + tag).c_str(), decode_into_bench<detail::decode_samples>, &c);
    benchmark::RegisterBenchmark(("decode_into_reference/" + tag).c_str(),
                                 decode_into_bench<detail::reference_decode_samples>, &c);
    benchmark::RegisterBenchmark(("zstd19_decode+integrate/" + tag).c_str(),
                                 c.wide ? zstd_bench<int64_t> : zstd_bench<int32_t>, &c);
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
}
