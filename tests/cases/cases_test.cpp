// The case data: the Rabbit and Flower drawings, the pocketing plans, Sphere, Bottle and Handset generators.
#include "cases/finishing.h"
#include "cases/pocketing.h"
#include "drawing/svg_import.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace vepro::cases {
namespace {

std::vector<drawing::BaseSet> import_drawing(const std::string& name, double size_mm, double step_um) {
  std::ifstream in(std::string(VEPRO_CASES_DRAWINGS) + "/" + name + "/" + name + ".svg");
  std::ostringstream text;
  text << in.rdbuf();
  return drawing::import_svg(text.str(), {size_mm, kCountsPerMm, step_um});
}

struct Extent {
  double width, height;  // mm
};
Extent extent(const std::vector<drawing::BaseSet>& sets) {
  std::int32_t min_x = INT32_MAX, min_y = INT32_MAX, max_x = INT32_MIN, max_y = INT32_MIN;
  for (const auto& s : sets)
    for (const auto& p : s.points)
      min_x = std::min(min_x, p.x), max_x = std::max(max_x, p.x), min_y = std::min(min_y, p.y), max_y = std::max(max_y, p.y);
  return {(max_x - min_x) / kCountsPerMm, (max_y - min_y) / kCountsPerMm};
}

bool inside(const drawing::BaseSet& polygon, drawing::CountPoint q) {
  bool in = false;
  const auto& p = polygon.points;
  for (std::size_t i = 0, j = p.size() - 1; i < p.size(); j = i++)
    if ((p[i].y > q.y) != (p[j].y > q.y) &&
        q.x < p[j].x + (double(q.y) - p[j].y) * (double(p[i].x) - p[j].x) / (double(p[i].y) - p[j].y))
      in = !in;
  return in;
}

// Smallest distance between two sets (mm), on every 25th point (under 0.2 mm apart: far below the clearances).
double clearance(const drawing::BaseSet& a, const drawing::BaseSet& b) {
  double best = 1e18;
  for (std::size_t i = 0; i < a.points.size(); i += 25)
    for (std::size_t j = 0; j < b.points.size(); j += 25)
      best = std::min(best, std::hypot(double(a.points[i].x) - b.points[j].x, double(a.points[i].y) - b.points[j].y));
  return best / kCountsPerMm;
}

void expect_pocket_drawing(const std::vector<drawing::BaseSet>& imported, std::size_t sets, double min_clearance_mm) {
  std::vector<drawing::BaseSet> s = imported;
  orient_for_pocketing(s);
  ASSERT_EQ(s.size(), sets);
  EXPECT_GT(twice_signed_area(s[0]), 0);
  for (std::size_t i = 1; i < s.size(); ++i) {
    EXPECT_TRUE(s[i].closed);
    EXPECT_LT(twice_signed_area(s[i]), 0) << "island " << i;
    for (std::size_t k = 0; k < s[i].points.size(); k += 97) {
      EXPECT_TRUE(inside(s[0], s[i].points[k])) << "island " << i;
    }
    for (std::size_t j = 0; j < s.size(); ++j) {
      if (j == i) continue;
      EXPECT_GT(clearance(s[i], s[j]), min_clearance_mm) << "sets " << i << " and " << j;
    }
  }
}

std::size_t total_points(const std::vector<drawing::BaseSet>& sets) {
  std::size_t n = 0;
  for (const auto& s : sets) n += s.points.size();
  return n;
}

TEST(Cases, RabbitDrawingHasElevenBaseSetsOfTableSize) {
  const auto sets = import_drawing("rabbit", 244.1, 7.47);
  EXPECT_NEAR(extent(sets).width, 244.1, 0.01);
  EXPECT_NEAR(extent(sets).height, 187.2, 2.0);
  EXPECT_NEAR(static_cast<double>(total_points(sets)), 220011, 1000);  // Table 5-10
  expect_pocket_drawing(sets, 11, 3.0);
}

TEST(Cases, FlowerDrawingHasOuterBoundaryAndIslands) {
  const auto sets = import_drawing("flower", 189.4, 6.01);
  EXPECT_NEAR(extent(sets).width, 189.4, 0.01);
  EXPECT_NEAR(extent(sets).height, 182.1, 4.0);
  EXPECT_NEAR(static_cast<double>(total_points(sets)), 220022, 1000);
  expect_pocket_drawing(sets, 9, 10.0);
}

TEST(Cases, OrientationPutsLargestSetFirstCounterClockwise) {
  drawing::BaseSet island{{{10, 10}, {10, 20}, {20, 20}, {20, 10}}, true};  // clockwise already
  drawing::BaseSet outer{{{0, 0}, {0, 100}, {100, 100}, {100, 0}}, true};   // clockwise: must be reversed
  std::vector<drawing::BaseSet> sets{island, outer};
  orient_for_pocketing(sets);
  EXPECT_EQ(sets[0].points.size(), 4u);
  EXPECT_DOUBLE_EQ(twice_signed_area(sets[0]), 2 * 100 * 100);
  EXPECT_DOUBLE_EQ(twice_signed_area(sets[1]), -2 * 10 * 10);
  std::vector<drawing::BaseSet> open{{{{0, 0}, {1, 1}, {2, 0}}, false}};
  EXPECT_THROW(orient_for_pocketing(open), std::invalid_argument);
}

TEST(Cases, ClearingRadiusOfASquareIsHalfItsSide) {
  drawing::BaseSet square;
  square.closed = true;
  for (int i = 0; i < 400; ++i) square.points.push_back({i * 100, 0});
  for (int i = 0; i < 400; ++i) square.points.push_back({40000, i * 100});
  for (int i = 0; i < 400; ++i) square.points.push_back({40000 - i * 100, 40000});
  for (int i = 0; i < 400; ++i) square.points.push_back({0, 40000 - i * 100});
  EXPECT_NEAR(clearing_radius({square}), 20000, 300);
}

TEST(Cases, PocketingPlanClearsFirstThenMachinesTheRest) {
  // Table 5-8 Rabbit: 6 mm and 4 mm and 2 mm at 2.5 mm depth, then 2 mm at 3.5 mm; clearing radius 10 mm.
  const PocketPlan plan = plan_pocketing(rabbit_sequences(), 10000, 20);
  const std::vector<std::int32_t> expected{-3000, -6000, -9000,                                   // clear, 6 mm
                                           -2000,                                                 // rest, 4 mm
                                           -1000,                                                 // rest, 2 mm
                                           -1000, -2000, -3000, -4000, -5000, -6000, -7000, -8000, -9000};
  EXPECT_EQ(plan.offsets, expected);
  ASSERT_EQ(plan.levels.size(), 4u);
  EXPECT_EQ(plan.levels[0].z, 17500);
  EXPECT_EQ(plan.levels[0].end, 3u);
  EXPECT_EQ(plan.levels[1].end, 4u);
  EXPECT_EQ(plan.levels[2].end, 5u);
  EXPECT_EQ(plan.levels[3].z, 16500);
  EXPECT_EQ(plan.levels[3].end, expected.size());
}

TEST(Cases, PocketingCaseIsCentredOnTheWorkpieceWithAllTables) {
  const CaseData data = make_pocketing_case("rabbit", import_drawing("rabbit", 244.1, 7.47), rabbit_sequences());
  std::set<std::string> names;
  for (const auto& t : data.tables) names.insert(t.name);
  EXPECT_EQ(names, (std::set<std::string>{"base", "bcur", "offsets", "levels", "initial"}));
  const CaseTable& base = data.tables[0];
  std::int64_t min_x = INT64_MAX, max_x = 0, max_set = 0;
  for (const auto& row : base.rows) min_x = std::min(min_x, row[1]), max_x = std::max(max_x, row[1]), max_set = std::max(max_set, row[0]);
  EXPECT_EQ(max_set, 10);
  EXPECT_NEAR(static_cast<double>(min_x + max_x), 300000, 2);  // centred in 300 mm
  const CaseTable& bcur = data.tables[1];
  EXPECT_EQ(bcur.rows.size(), base.rows.size() + 10);  // base rows (closing repeats included), a separator between sets
  EXPECT_EQ(bcur.rows.front(), (std::vector<std::int64_t>{base.rows[0][1], base.rows[0][2]}));
  std::size_t separators = 0;
  for (std::size_t i = 1; i < bcur.rows.size(); ++i) {
    if (bcur.rows[i][0] != INT32_MIN) continue;
    ++separators;
    EXPECT_EQ(bcur.rows[i][1], INT32_MIN);
    EXPECT_NE(bcur.rows[i - 1][0], INT32_MIN);
  }
  EXPECT_EQ(separators, 10u);
  const CaseTable& offsets = data.tables[2];
  for (const auto& row : offsets.rows) EXPECT_LT(row[1], 0);
  EXPECT_GT(offsets.rows.size(), 20u);
}

const CaseTable& table(const CaseData& data, const std::string& name) {
  for (const auto& t : data.tables)
    if (t.name == name) return t;
  throw std::runtime_error("no table " + name);
}

TEST(Cases, SphereOffsetsFollowTheSectionRadius) {
  const CaseData sphere = make_sphere();
  const auto& base = table(sphere, "base");
  ASSERT_EQ(base.rows.size(), kFinishingCurvePoints);
  for (const auto& row : base.rows) EXPECT_NEAR(std::hypot(row[1] - 50000.0, double(row[2])), 50000, 1);
  EXPECT_EQ(base.rows.front()[1], 100000);  // +X first: counter-clockwise in XZ
  EXPECT_EQ(base.rows.back()[1], 0);
  const auto& offsets = table(sphere, "offsets");
  ASSERT_EQ(offsets.rows.size(), 100u);
  for (std::size_t i = 0; i < 100; ++i) {
    const double y = 0.5 + i - 50;  // mm from the centre
    EXPECT_EQ(offsets.rows[i][1], std::lround((std::sqrt(2500 - y * y) - 50) * 1000)) << i;
  }
  EXPECT_EQ(table(sphere, "initial").rows[0], (std::vector<std::int64_t>{0, 500, 55000, 1000, 5000}));
}

TEST(Cases, BottleProfileStaysWithinItsMainRadius) {
  const CaseData bottle = make_bottle();
  const auto& offsets = table(bottle, "offsets");
  ASSERT_EQ(offsets.rows.size(), 100u);
  for (const auto& row : offsets.rows) {
    EXPECT_LE(row[1], 0);
    EXPECT_GE(row[1], -20000 + 7000);  // every section radius is at least 7 mm
  }
  EXPECT_EQ(offsets.rows[50][1], 0);     // body: the base semicircle itself
  EXPECT_LT(offsets.rows[88][1], -9000);  // neck
}

TEST(Cases, HandsetHasFiftyDifferentCurvesWithinItsBox) {
  const CaseData handset = make_handset();
  const auto& base = table(handset, "base");
  ASSERT_EQ(base.rows.size(), 50 * kFinishingCurvePoints);
  std::int64_t max_x = 0, min_x = INT64_MAX, max_z = 0, min_z = INT64_MAX;
  for (const auto& row : base.rows)
    max_x = std::max(max_x, row[1]), min_x = std::min(min_x, row[1]), max_z = std::max(max_z, row[2]), min_z = std::min(min_z, row[2]);
  EXPECT_EQ(min_x, 0);
  EXPECT_NEAR(static_cast<double>(max_x), 86000, 1);
  EXPECT_NEAR(static_cast<double>(max_z), 36000, 1);
  EXPECT_GE(min_z, 0);
  const auto& initial = table(handset, "initial").rows[0];
  EXPECT_EQ(initial[3] * 50, 240000);  // 50 curves spread over 240 mm
  std::set<std::vector<std::int64_t>> distinct;
  for (std::size_t c = 0; c < 50; ++c) {
    std::vector<std::int64_t> curve;
    for (std::size_t i = 0; i < kFinishingCurvePoints; ++i) {
      const auto& row = base.rows[c * kFinishingCurvePoints + i];
      EXPECT_EQ(row[0], static_cast<std::int64_t>(c));
      curve.push_back(row[1]);
      curve.push_back(row[2]);
    }
    distinct.insert(curve);
  }
  EXPECT_EQ(distinct.size(), 50u);
  for (const auto& row : table(handset, "offsets").rows) EXPECT_EQ(row[1], 0);
  EXPECT_EQ(table(handset, "mx").rows.size(), 50u);
}

}  // namespace
}  // namespace vepro::cases
