// Runs the fast and the reference ΔY10 decoder cores side by side and says where they differ (tests and fuzz).
#pragma once

#include "dy10/dy10.h"
#include "dy10/image.h"

#include <algorithm>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace vepro::dy10::testing {

// What one core makes of an image read in calls of `chunk` samples: the samples, the state after the last
// sample, the image's word count from finish(), or the message of the first error.
struct Outcome {
  std::vector<int64_t> samples;
  detail::State state;
  uint64_t words_used = 0;
  std::optional<std::string> error;
};

using Core = void (*)(const detail::Layout&, detail::State&, int64_t*, uint32_t);

inline Outcome run_core(Core core, std::span<const uint32_t> words, uint32_t chunk) {
  Outcome outcome;
  try {
    const detail::Layout layout = detail::parse_header(words);
    outcome.samples.resize(layout.samples);
    while (outcome.state.sample < layout.samples) {
      const uint32_t count = std::min(chunk, layout.samples - outcome.state.sample);
      core(layout, outcome.state, outcome.samples.data() + outcome.state.sample, count);
    }
    outcome.words_used = detail::finish(layout, outcome.state);
  } catch (const Error& e) {
    outcome.error = e.what();
    outcome.samples.resize(outcome.state.sample);  // what was complete before the failing call
  }
  return outcome;
}

inline bool same_state(const detail::State& a, const detail::State& b) {
  return a.sample == b.sample && a.item_bit == b.item_bit && a.sf_bit == b.sf_bit && a.zf_bit == b.zf_bit &&
         a.items == b.items && a.run_left == b.run_left && a.last_was_zero == b.last_was_zero && a.acc == b.acc;
}

// Empty when both cores agree on the samples, the final state, the word count and the error message; else
// what differs. After an error only the message is compared: a core may stop inside the failing call at
// another sample, the reference's messages name the place themselves.
inline std::string difference(std::span<const uint32_t> words, uint32_t chunk) {
  const Outcome fast = run_core(detail::decode_samples, words, chunk);
  const Outcome reference = run_core(detail::reference_decode_samples, words, chunk);
  if (fast.error != reference.error)
    return "error: fast '" + fast.error.value_or("none") + "', reference '" + reference.error.value_or("none") + "'";
  if (fast.error) return {};
  if (fast.samples != reference.samples) {
    const auto at = std::mismatch(fast.samples.begin(), fast.samples.end(), reference.samples.begin());
    return "samples differ from sample " + std::to_string(at.first - fast.samples.begin());
  }
  if (!same_state(fast.state, reference.state)) return "the states after the last sample differ";
  if (fast.words_used != reference.words_used) return "the word counts differ";
  return {};
}

}  // namespace vepro::dy10::testing
