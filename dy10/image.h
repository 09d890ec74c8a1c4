// The decoder's core, shared by the one-shot decoder and the streaming cursor: header parsing and a resumable state.
#pragma once

#include "dy10.h"

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace vepro::dy10::detail {

// Where the fields of one image lie inside the words given; built only from a header that passed every check.
struct Layout {
  const uint32_t* image = nullptr;
  uint64_t available = 0;  // words given, the image may be shorter
  int order = 0;
  uint32_t samples = 0;
  uint32_t lf_words = 0;
  uint32_t zf_index = 0;
  std::array<int64_t, kMaxOrder> ic{};

  uint64_t lf_start() const { return kHeaderWords + order; }
  uint64_t af_start() const { return lf_start() + lf_words; }
  uint64_t sf_start() const { return af_start() + lf_words; }
  uint64_t sf_words() const { return zf_index - sf_start(); }
};

// Everything needed to resume decoding at sample `sample`; the cursor keeps one per checkpoint.
struct State {
  uint32_t sample = 0;       // samples produced so far
  uint64_t item_bit = 0;     // LF/AF bit of the next item
  uint64_t sf_bit = 0;
  uint64_t zf_bit = 0;
  uint64_t items = 0;        // items read; its parity gives the next LF bit
  uint64_t run_left = 0;     // zeros of the current run still to produce
  bool last_was_zero = false;  // zero items never follow each other: runs are maximal
  std::array<int64_t, kMaxOrder> acc{};  // acc[j] = (∇^j y)[sample - 1]
};

Layout parse_header(std::span<const uint32_t> words);

// Produces the next `count` samples (at most the samples left) into `out`; throws Error at the first
// inconsistency. This is the fast decoder (decode_fast.cpp) that decode(), the cursor and DDY run.
void decode_samples(const Layout& layout, State& state, int64_t* out, uint32_t count);

// The same contract, read by the scalar reference decoder (decode_reference.cpp). The fast decoder hands it
// every part it does not take, so the two accept the same images with the same samples, states and errors;
// the tests and fuzz/dy10/fuzz_fast_vs_reference.cpp compare them.
void reference_decode_samples(const Layout& layout, State& state, int64_t* out, uint32_t count);

// Throws Error "word W bit B (FIELD): reason"; `bit` counts from the field's first word `field_word`.
[[noreturn]] [[gnu::cold]] void fail_at(uint64_t field_word, uint64_t bit, std::string_view field, std::string reason);

// All samples from `state` on, grown chunk by chunk.
std::vector<int64_t> decode_all(const Layout& layout, State& state);

// After the last sample: checks the padding and word counts of every field; returns the image's word count.
uint64_t finish(const Layout& layout, const State& state);

}  // namespace vepro::dy10::detail
