// Differential fuzzing of offset() against Clipper's round offset (issue 27): the input's first 9 bytes pick a
// staircase case (tests/amobs/staircase.h: seed, kind, size, radius, flags); both offset directions must match
// Clipper in loop count and within 3 counts (Hausdorff), or the run aborts with the case to paste into
// tests/amobs/staircase_test.cpp (FoundByTheFuzzer) and its bytes into fuzz/amobs/corpus/staircase/.
#include "amobs/amobs.h"
#include "tests/amobs/staircase.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>

using namespace vepro::amobs;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 9) return 0;
  const test::StaircaseCase c = test::from_bytes(data, size);
  const std::vector<Polyline> sets = test::staircase(c);
  if (sets.empty()) return 0;
  for (int sign : {1, -1}) {
    test::StaircaseCase d = c;
    d.radius = static_cast<std::int16_t>(sign * (c.radius == -32768 ? 32767 : c.radius));
    const double r = test::radius_of(d);
    const test::Comparison result = test::compare_with_clipper(sets, r);
    if (!result.ok()) {
      std::fprintf(stderr, "staircase %s, r = %g: %s\n", test::describe(d).c_str(), r, test::describe(result).c_str());
      std::abort();
    }
  }
  return 0;
}
