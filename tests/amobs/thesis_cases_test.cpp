// The thesis' test cases (Fig. 3-5): Club- and Doodle-like curves at ±2.5..12.5 mm against Clipper (slow).
#include "amobs/amobs.h"
#include "amobs/shapes.h"
#include "reference.h"

#include <gtest/gtest.h>

namespace vepro::amobs {
namespace {

TEST(ThesisCases, ClubMatchesClipperAtFig35Radii) {
  const std::vector<Polyline> club{shapes::club(10000)};
  for (double r : {2500.0, 5000.0, 7500.0, 10000.0, 12500.0})
    for (double sign : {1.0, -1.0}) test::expect_matches_clipper(club, sign * r, "club");
}

TEST(ThesisCases, DoodleMatchesClipperAtFig35Radii) {
  const std::vector<Polyline> doodle{shapes::doodle(20000)};
  for (double r : {2500.0, 5000.0, 7500.0, 10000.0, 12500.0})
    for (double sign : {1.0, -1.0}) test::expect_matches_clipper(doodle, sign * r, "doodle");
}

}  // namespace
}  // namespace vepro::amobs
