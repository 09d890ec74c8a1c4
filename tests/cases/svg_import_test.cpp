// SVG import: document errors by line:col, scaling, y flip, closed sets, constant arc-length sampling.
#include "cases/svg_import.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>

namespace vepro::cases {
namespace {

std::string svg(const std::string& body) { return "<svg xmlns=\"http://www.w3.org/2000/svg\">\n" + body + "\n</svg>\n"; }

SourcePosition error_at(const std::string& text, const ImportOptions& options = {100, 1000, 10}) {
  try {
    import_svg(text, options);
  } catch (const SvgError& e) {
    return e.where;
  }
  ADD_FAILURE() << "no error for: " << text;
  return {};
}

double distance(CountPoint a, CountPoint b) { return std::hypot(double(a.x) - b.x, double(a.y) - b.y); }

TEST(SvgImport, ScalesLargerExtentFlipsYAndKeepsClosedSetsUnrepeated) {
  // A 40 x 20 rectangle, 100 mm wide after scaling: 2.5 mm per unit, 1000 counts/mm, 1 mm step.
  const auto sets = import_svg(svg("<path d=\"M10 10 h40 v20 h-40 z\"/>"), {100, 1000, 1000});
  ASSERT_EQ(sets.size(), 1u);
  const auto& p = sets[0].points;
  EXPECT_TRUE(sets[0].closed);
  ASSERT_EQ(p.size(), 300u);  // perimeter 300 mm at 1 mm
  EXPECT_EQ(p[0], (CountPoint{0, 50000}));  // SVG (10,10) is the top-left corner: machine y = 50 mm
  EXPECT_EQ(p[100], (CountPoint{100000, 50000}));
  EXPECT_EQ(p[150], (CountPoint{100000, 0}));  // SVG y grows downwards, machine y upwards
  EXPECT_EQ(p[250], (CountPoint{0, 0}));
  EXPECT_EQ(p.back(), (CountPoint{0, 49000}));  // last sample one step before the start, not the start again
}

TEST(SvgImport, OpenSubpathKeepsBothEnds) {
  const auto sets = import_svg(svg("<path d=\"M0 0 L10 0\"/>"), {10, 100, 1000});
  ASSERT_EQ(sets[0].points.size(), 11u);
  EXPECT_FALSE(sets[0].closed);
  EXPECT_EQ(sets[0].points.front(), (CountPoint{0, 0}));
  EXPECT_EQ(sets[0].points.back(), (CountPoint{1000, 0}));
}

TEST(SvgImport, SubpathsAndPathElementsAreBaseSetsInOrder) {
  const auto sets = import_svg(svg("<path d=\"M0 0 H10 V10 Z M2 2 h1 v1 z\"/>\n<g><path d=\"M5 5 L6 6\"/></g>"),
                               {10, 1000, 100});
  ASSERT_EQ(sets.size(), 3u);
  EXPECT_TRUE(sets[0].closed);
  EXPECT_TRUE(sets[1].closed);
  EXPECT_FALSE(sets[2].closed);
}

TEST(SvgImport, CircleSamplesLieOnTheCircleAtConstantSpacing) {
  // Circle of radius 50 units drawn by two arcs; 100 mm across -> radius 50 mm; step 0.1 mm at 1000 counts/mm.
  const auto sets = import_svg(svg("<path d=\"M100 50 A50 50 0 0 1 0 50 A50 50 0 0 1 100 50 Z\"/>"), {100, 1000, 100});
  const auto& p = sets[0].points;
  const double circumference = 2 * std::numbers::pi * 50;  // mm
  EXPECT_EQ(p.size(), static_cast<std::size_t>(std::round(circumference / 0.1)));
  const double spacing = circumference / static_cast<double>(p.size()) * 1000;  // counts
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_NEAR(distance(p[i], {50000, 50000}), 50000, 1.0) << i;  // rounding to counts: within one count
    EXPECT_NEAR(distance(p[i], p[(i + 1) % p.size()]), spacing, 1.5) << i;
  }
}

TEST(SvgImport, SpacingIsUniformAcrossMixedSegmentsAndCorners) {
  // Line, cubic, quadratic and arc in one open subpath; chords between samples equal the step except at corners.
  const auto sets = import_svg(svg("<path d=\"M0 0 L40 0 C60 0 60 40 40 40 Q20 60 0 40 A20 20 0 0 1 0 0\"/>"),
                               {100, 1000, 50});
  const auto& p = sets[0].points;
  ASSERT_GT(p.size(), 1000u);
  std::size_t near_step = 0;
  double smallest = 1e9;
  for (std::size_t i = 1; i < p.size(); ++i) {
    const double d = distance(p[i - 1], p[i]);
    smallest = std::min(smallest, d);
    if (std::fabs(d - 50) <= 1.5) ++near_step;
  }
  EXPECT_GT(smallest, 30);  // a corner shortens one chord, never collapses it
  EXPECT_GE(near_step, p.size() - 1 - 4);  // only the samples straddling the 3 corners may differ
}

TEST(SvgImport, DocumentErrorsGiveLineAndColumn) {
  const auto at = [](const std::string& text) {
    const SourcePosition p = error_at(text);
    return std::to_string(p.line) + ":" + std::to_string(p.column);
  };
  EXPECT_EQ(at("<svg>\n  <path d=\"M0 0 L1 x\"/>\n</svg>"), "2:20");  // column of the bad byte inside d
  EXPECT_EQ(at("<svg>\n<path d=\"M0 0 L1 1\">\n</svg>"), "3:1");      // mismatched closing tag
  EXPECT_EQ(at("<svg><path d='M0 0 L1 1'/>"), "1:1");                 // never closed
  EXPECT_EQ(at("<svg><path d=M0/></svg>"), "1:14");                   // unquoted
  EXPECT_EQ(at("<svg><!-- open"), "1:6");
  EXPECT_EQ(at("<html/>"), "1:1");
  EXPECT_EQ(at("<svg></svg>"), "1:12");                               // no path at all
  EXPECT_EQ(at("<svg>\n<g transform=\"scale(2)\"><path d=\"M0 0 L1 1\"/></g></svg>"), "2:4");
  EXPECT_EQ(at("<svg><circle r=\"5\"/><path d=\"M0 0 L1 1\"/></svg>"), "1:6");
  EXPECT_EQ(at("<svg><path d=\"M0 0 L1&#32;1\"/></svg>"), "1:22");
  EXPECT_EQ(at("<svg><path d=\"M0 0 L0 0\"/></svg>"), "1:1");  // draws nothing: no extent
  EXPECT_EQ(at("<svg><path d=\"M0 0 L5 5\"/><path d=\"M1 1 L1 1\"/></svg>"), "1:36");  // zero-length subpath
}

TEST(SvgImport, HiddenContainersAreSkipped) {
  const auto sets = import_svg(svg("<defs><path d=\"M0 0 L100 100\" transform=\"x\"/><circle r=\"1\"/></defs>"
                                   "<!-- <path d=\"bad\"/> --><?pi x?><path d=\"M0 0 L10 0\"/>"),
                               {10, 100, 1000});
  ASSERT_EQ(sets.size(), 1u);
  EXPECT_EQ(sets[0].points.size(), 11u);
}

TEST(SvgImport, RefusesBadOptionsAndTooManyPoints) {
  const std::string drawing = svg("<path d=\"M0 0 L10 0\"/>");
  EXPECT_THROW(import_svg(drawing, {0, 1000, 10}), std::invalid_argument);
  EXPECT_THROW(import_svg(drawing, {10, 1000, 0.5}), std::invalid_argument);  // below one count
  EXPECT_THROW(import_svg(drawing, {1e6, 1e4, 10}), std::invalid_argument);   // beyond 32-bit counts
  EXPECT_EQ(error_at(drawing, {100, 1000, 1, 1000}).column, 10u);  // at the subpath
}

TEST(SvgImport, CsvHasOneRowPerPointWithSetIndexAndRepeatsTheStartOfClosedSets) {
  std::ostringstream out;
  write_base_csv(out, {{{{1, 2}, {3, 4}, {5, 2}}, true}, {{{5, 6}, {7, 8}}, false}});
  EXPECT_EQ(out.str(), "set,x,y\n0,1,2\n0,3,4\n0,5,2\n0,1,2\n1,5,6\n1,7,8\n");
}

}  // namespace
}  // namespace vepro::cases
