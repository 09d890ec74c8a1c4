// The thesis' test cases against Clipper (slow): Club- and Doodle-like curves at ±2.5..12.5 mm (Fig. 3-5), and the
// Rabbit pocket (outline and islands, rounded to whole counts) at large radii.
#include "amobs/amobs.h"
#include "amobs/shapes.h"
#include "drawing/svg_import.h"
#include "reference.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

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

// The Rabbit as `vepro import` reads it, at a 50 µm step (33k points; Clipper is too slow for the case's 7.47 µm).
// Its dense concave outline once gave dozens of phantom loops at r = -12 mm, and rounding noise made the
// intersection work explode at 7.47 µm (issue 4).
TEST(ThesisCases, RabbitPocketMatchesClipperAtLargeRadii) {
  std::ifstream in(VEPRO_RABBIT_SVG);
  ASSERT_TRUE(in) << VEPRO_RABBIT_SVG;
  std::stringstream text;
  text << in.rdbuf();
  std::vector<Polyline> rabbit;
  for (const auto& set : drawing::import_svg(text.str(), {244.1, 1000, 50})) {
    Polyline p{{}, true};
    for (const auto& q : set.points) p.points.push_back({double(q.x), double(q.y)});
    rabbit.push_back(std::move(p));
  }
  ASSERT_EQ(rabbit.size(), 11u);
  for (double r : {1000.0, 5000.0, 12000.0})
    for (double sign : {1.0, -1.0}) test::expect_matches_clipper(rabbit, sign * r, "rabbit");
}

}  // namespace
}  // namespace vepro::amobs
