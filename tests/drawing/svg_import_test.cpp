// SVG import: the 1:1 frame and --size, the material region (fill rules, unions, islands, invisible paint),
// strokes, transforms and <use>, warnings and errors by line:col, sampling and the CSV.
#include "drawing/svg_import.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace vepro::drawing {
namespace {

// A 100 x 100 mm drawing (user unit = 1 mm) around `body`.
std::string svg(const std::string& body) {
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"100mm\" height=\"100mm\" viewBox=\"0 0 100 100\">\n" + body +
         "\n</svg>\n";
}

drawing::ImportOptions at_1to1(double step_um = 100) { return {0, 1000, step_um}; }

double area(const drawing::BaseSet& s) {  // counts², positive counter-clockwise
  double twice = 0;
  for (std::size_t i = 0, j = s.points.size() - 1; i < s.points.size(); j = i++)
    twice += double(s.points[j].x) * s.points[i].y - double(s.points[i].x) * s.points[j].y;
  return twice / 2;
}

struct Bounds {
  std::int32_t min_x, min_y, max_x, max_y;
};
Bounds bounds(const std::vector<drawing::BaseSet>& sets) {
  Bounds b{INT32_MAX, INT32_MAX, INT32_MIN, INT32_MIN};
  for (const auto& s : sets)
    for (const auto& p : s.points)
      b = {std::min(b.min_x, p.x), std::min(b.min_y, p.y), std::max(b.max_x, p.x), std::max(b.max_y, p.y)};
  return b;
}

double total_area(const std::vector<drawing::BaseSet>& sets) {
  double a = 0;
  for (const auto& s : sets) a += area(s);
  return a;
}

struct Captured {
  std::vector<drawing::SvgWarning> warnings;
  std::vector<drawing::BaseSet> sets;
};
Captured import_with_warnings(const std::string& text, drawing::ImportOptions options = at_1to1()) {
  Captured c;
  options.warn = [&](const drawing::SvgWarning& w) { c.warnings.push_back(w); };
  c.sets = drawing::import_svg(text, options);
  return c;
}

std::string error_at(const std::string& text, const drawing::ImportOptions& options = at_1to1()) {
  try {
    drawing::import_svg(text, options);
  } catch (const SvgError& e) {
    return std::to_string(e.where.line) + ":" + std::to_string(e.where.column) + " " + e.what();
  }
  ADD_FAILURE() << "no error for: " << text;
  return {};
}

TEST(SvgImport, OneToOneKeepsMillimetresWithTheViewportBottomLeftAsOrigin) {
  // A 20 x 10 mm rectangle whose top edge is 5 mm below the top of a 100 mm high drawing.
  const auto sets = drawing::import_svg(svg("<path d=\"M10 5 h20 v10 h-20 z\"/>"), at_1to1(1000));
  ASSERT_EQ(sets.size(), 1u);
  EXPECT_TRUE(sets[0].closed);
  EXPECT_EQ(sets[0].points.size(), 60u);  // perimeter 60 mm at 1 mm
  const Bounds b = bounds(sets);
  EXPECT_EQ(b.min_x, 10000);
  EXPECT_EQ(b.max_x, 30000);
  EXPECT_EQ(b.min_y, 85000);  // SVG y 15 -> 100 - 15 mm
  EXPECT_EQ(b.max_y, 95000);
  EXPECT_NEAR(area(sets[0]), 20000.0 * 10000, 1e-6);  // counter-clockwise although drawn clockwise on screen
}

TEST(SvgImport, UnitsViewBoxAndPreserveAspectRatio) {
  // 96 px = 1 in; viewBox 0 0 10 10 into 192 x 96 px, centred (xMidYMid meet): 1 user unit = 9.6 px.
  const std::string drawing =
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"192\" height=\"96px\" viewBox=\"0 0 10 10\">"
      "<rect width=\"10\" height=\"10\"/></svg>";
  const Bounds b = bounds(drawing::import_svg(drawing, at_1to1()));
  EXPECT_NEAR(b.min_x, 12700, 1);  // (192 - 96) / 2 px = 12.7 mm
  EXPECT_NEAR(b.max_x, 38100, 1);
  EXPECT_NEAR(b.min_y, 0, 1);
  EXPECT_NEAR(b.max_y, 25400, 1);
  drawing::ImportOptions doubled = at_1to1();
  doubled.scale = 2;
  EXPECT_NEAR(bounds(import_svg(drawing, doubled)).max_x, 76200, 1);
  for (const char* unit : {"in", "cm", "pt", "pc"}) {
    const std::string one = std::string("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"1") + unit + "\" height=\"1" +
                            unit + "\" viewBox=\"0 0 1 1\"><rect width=\"1\" height=\"1\"/></svg>";
    const double mm = std::string(unit) == "in" ? 25.4 : std::string(unit) == "cm" ? 10 : std::string(unit) == "pt" ? 25.4 / 72 : 25.4 / 6;
    EXPECT_NEAR(bounds(import_svg(one, at_1to1(10))).max_x, mm * 1000, 1) << unit;
  }
}

TEST(SvgImport, SizeScalesTheRegionsLargerSideAndPutsItsCornerAtTheOrigin) {
  const auto sets = drawing::import_svg(svg("<path d=\"M10 10 h40 v20 h-40 z\"/>"), {100, 1000, 1000});
  const Bounds b = bounds(sets);
  EXPECT_EQ(b.min_x, 0);
  EXPECT_EQ(b.min_y, 0);
  EXPECT_EQ(b.max_x, 100000);
  EXPECT_EQ(b.max_y, 50000);
  EXPECT_EQ(sets[0].points.size(), 300u);
}

TEST(SvgImport, EvenOddHoleIsAClockwiseIslandAfterItsOuterContour) {
  const auto sets = drawing::import_svg(svg("<path fill-rule=\"evenodd\" d=\"M10 10h40v40H10z M20 20h20v20H20z\"/>"), at_1to1());
  ASSERT_EQ(sets.size(), 2u);
  EXPECT_NEAR(area(sets[0]), 40000.0 * 40000, 1e3);
  EXPECT_NEAR(area(sets[1]), -20000.0 * 20000, 1e3);
  // The same subpaths under nonzero wind the same way: no hole.
  const auto filled = import_svg(svg("<path d=\"M10 10h40v40H10z M20 20h20v20H20z\"/>"), at_1to1());
  EXPECT_EQ(filled.size(), 1u);
  // Reversed inner subpath: a hole under nonzero too.
  EXPECT_EQ(import_svg(svg("<path d=\"M10 10h40v40H10z M20 20v20h20V20z\"/>"), at_1to1()).size(), 2u);
}

TEST(SvgImport, OverlappingShapesMergeAndASelfCrossingPathBecomesSimpleContours) {
  const auto merged = drawing::import_svg(svg("<rect x=\"10\" y=\"10\" width=\"30\" height=\"30\"/><circle cx=\"40\" cy=\"40\" r=\"15\"/>"), at_1to1());
  ASSERT_EQ(merged.size(), 1u);
  const double expected = 900 + std::numbers::pi * 225 - std::numbers::pi * 225 / 4;  // mm², a quarter overlaps
  EXPECT_NEAR(total_area(merged) / 1e6, expected, 0.2);
  // A bow tie crosses itself: two triangles, both counter-clockwise.
  const auto bowtie = import_svg(svg("<path d=\"M10 10 L50 50 L50 10 L10 50 Z\"/>"), at_1to1());
  ASSERT_EQ(bowtie.size(), 2u);
  EXPECT_GT(area(bowtie[0]), 0);
  EXPECT_GT(area(bowtie[1]), 0);
}

TEST(SvgImport, InvisiblePaintIsNotMaterial) {
  // Tabler's invisible 24 x 24 frame and friends: none, zero opacities, hidden, display:none, transparent.
  const std::string hidden =
      "<path stroke=\"none\" fill=\"none\" d=\"M0 0h100v100H0z\"/>"
      "<path style=\"fill:none\" d=\"M0 0h100v100H0z\"/><path opacity=\"0\" d=\"M0 0h100v100H0z\"/>"
      "<path fill-opacity=\"0\" d=\"M0 0h100v100H0z\"/><path visibility=\"hidden\" d=\"M0 0h100v100H0z\"/>"
      "<g style=\"display:none\"><path d=\"M0 0h100v100H0z\"/></g><path fill=\"rgba(0,0,0,0)\" d=\"M0 0h100v100H0z\"/>"
      "<path fill=\"transparent\" d=\"M0 0h100v100H0z\"/>";
  const auto sets = drawing::import_svg(svg(hidden + "<g fill=\"currentColor\"><path d=\"M40 40h10v10h-10z\"/></g>"), at_1to1());
  ASSERT_EQ(sets.size(), 1u);
  EXPECT_NEAR(area(sets[0]), 1e8, 1e3);
  // Inheritance: the group's fill:none reaches the path, the path's own visibility wins over the group's.
  const auto inherited = import_svg(
      svg("<g style=\"fill:none\" stroke=\"none\"><path d=\"M0 0h100v100H0z\"/></g>"
          "<g visibility=\"hidden\"><path visibility=\"visible\" d=\"M40 40h10v10h-10z\"/></g>"),
      at_1to1());
  ASSERT_EQ(inherited.size(), 1u);
  EXPECT_NEAR(area(inherited[0]), 1e8, 1e3);
  EXPECT_NE(error_at(svg(hidden)).find("paints nothing"), std::string::npos);
}

TEST(SvgImport, FilledSubpathsCloseImplicitly) {
  // The subpath misses its start by 5 µm and has no Z: a fill closes it, so it is one closed contour.
  const auto sets = drawing::import_svg(svg("<path d=\"M10 10 H30 V30 H10 V10.005\"/>"), at_1to1());
  ASSERT_EQ(sets.size(), 1u);
  EXPECT_TRUE(sets[0].closed);
  EXPECT_NEAR(area(sets[0]), 4e8, 1e5);
}

TEST(SvgImport, StrokesBecomeOutlinesCentrelinesOrNothing) {
  const std::string line = svg("<path d=\"M20 50 H80\" fill=\"none\" stroke=\"black\" stroke-width=\"4\" stroke-linecap=\"round\"/>");
  const Captured outline = import_with_warnings(line);
  ASSERT_EQ(outline.sets.size(), 1u);
  EXPECT_NEAR(total_area(outline.sets) / 1e6, 60 * 4 + std::numbers::pi * 4, 0.05);  // a stadium
  ASSERT_EQ(outline.warnings.size(), 1u);
  EXPECT_NE(outline.warnings[0].message.find("outline"), std::string::npos);
  EXPECT_EQ(outline.warnings[0].where.line, 2u);
  const Bounds b = bounds(outline.sets);
  EXPECT_NEAR(b.min_x, 18000, 2);
  EXPECT_NEAR(b.max_y, 52000, 2);

  drawing::ImportOptions centre = at_1to1(1000);
  centre.strokes = drawing::Strokes::centerline;
  const auto open = drawing::import_svg(line, centre);
  ASSERT_EQ(open.size(), 1u);
  EXPECT_FALSE(open[0].closed);
  ASSERT_EQ(open[0].points.size(), 61u);
  EXPECT_EQ(open[0].points.front(), (drawing::CountPoint{20000, 50000}));
  EXPECT_EQ(open[0].points.back(), (drawing::CountPoint{80000, 50000}));

  drawing::ImportOptions ignore = at_1to1();
  ignore.strokes = drawing::Strokes::ignore;
  EXPECT_NE(error_at(line, ignore).find("fills nothing"), std::string::npos);

  // Butt caps and miter joins: a 40 x 40 square outline 2 wide is a 42-square minus a 38-square.
  const auto square = import_svg(svg("<rect x=\"30\" y=\"30\" width=\"40\" height=\"40\" fill=\"none\" stroke=\"#000\" stroke-width=\"2\"/>"),
                                 at_1to1());
  ASSERT_EQ(square.size(), 2u);
  EXPECT_NEAR(total_area(square) / 1e6, 42 * 42 - 38 * 38, 0.01);
}

TEST(SvgImport, TransformsComposeThroughGroups) {
  // translate(50 50) rotate(90) scale(2 1): the 10 x 5 rect at the origin becomes 10 wide, 20 high on screen.
  const auto sets = drawing::import_svg(
      svg("<g transform=\"translate(50 50)\"><rect width=\"10\" height=\"5\" transform=\"rotate(90) scale(2,1)\"/></g>"),
      at_1to1());
  const Bounds b = bounds(sets);
  EXPECT_NEAR(b.min_x, 45000, 1);
  EXPECT_NEAR(b.max_x, 50000, 1);
  EXPECT_NEAR(b.min_y, 30000, 1);  // screen y 50..70
  EXPECT_NEAR(b.max_y, 50000, 1);
  // rotate about a centre, skewX, matrix
  EXPECT_NEAR(bounds(import_svg(svg("<rect x=\"40\" y=\"40\" width=\"20\" height=\"20\" transform=\"rotate(45 50 50)\"/>"), at_1to1())).max_x,
              50000 + 10000 * std::numbers::sqrt2, 2);
  EXPECT_NEAR(total_area(import_svg(svg("<rect width=\"10\" height=\"10\" transform=\"skewX(45)\"/>"), at_1to1())), 1e8, 1e4);  // sampling cuts the acute corners
  EXPECT_NEAR(total_area(import_svg(svg("<rect width=\"10\" height=\"10\" transform=\"matrix(2 0 0 3 0 0)\"/>"), at_1to1())), 6e8, 1e3);
  // A mirroring transform keeps outer contours counter-clockwise.
  const auto mirrored = import_svg(svg("<rect width=\"10\" height=\"10\" transform=\"translate(50 0) scale(-1 1)\"/>"), at_1to1());
  EXPECT_GT(area(mirrored[0]), 0);
}

TEST(SvgImport, UseAndSymbolInstanceTheirTargets) {
  const auto sets = drawing::import_svg(
      svg("<defs><symbol id=\"s\" viewBox=\"0 0 1 1\"><rect width=\"1\" height=\"1\"/></symbol>"
          "<rect id=\"r\" width=\"5\" height=\"5\"/></defs>"
          "<use href=\"#s\" x=\"10\" y=\"10\" width=\"20\" height=\"20\"/>"
          "<use xmlns:xlink=\"http://www.w3.org/1999/xlink\" xlink:href=\"#r\" x=\"60\" y=\"60\"/>"),
      at_1to1());
  ASSERT_EQ(sets.size(), 2u);
  EXPECT_NEAR(total_area(sets) / 1e6, 400 + 25, 1e-3);
  EXPECT_NE(error_at(svg("<use href=\"#nothing\"/>")).find("not in the document"), std::string::npos);
  EXPECT_EQ(error_at(svg("<g id=\"a\"><use href=\"#a\"/></g>")).substr(0, 5), "2:22 ");  // at the href value
}

TEST(SvgImport, IgnoredContentIsWarnedAboutWithItsLine) {
  const Captured c = import_with_warnings(
      svg("<style>path:hover { fill: red }</style>\n<text>hi</text>\n<image href=\"x.png\"/>\n"
          "<path d=\"M0 0h10v10H0z\" clip-path=\"url(#c)\"/>\n<path d=\"M20 0h10v10H20z\" filter=\"url(#f)\"/>"));
  ASSERT_EQ(c.warnings.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(c.warnings[i].where.line, i + 2) << c.warnings[i].message;
  EXPECT_NE(c.warnings[0].message.find("'path:hover' is not applied"), std::string::npos);
  EXPECT_NE(c.warnings[1].message.find("<text>"), std::string::npos);
  EXPECT_NE(c.warnings[3].message.find("clip-path"), std::string::npos);
}

// The area of what a drawing fills, in mm².
double filled_mm2(const std::string& body) { return total_area(drawing::import_svg(svg(body), at_1to1())) / 1e6; }

TEST(SvgImport, StyleRulesCascadeAsCss) {
  const double pi = std::numbers::pi;
  // An outline circle styled by a class rule in <defs> is a ring, not a disc.
  const std::string ring = "<defs><style>.outline { fill: none; stroke: #000; stroke-width: 2 }</style></defs>"
                           "<circle class=\"outline\" cx=\"50\" cy=\"50\" r=\"10\"/>";
  EXPECT_NEAR(filled_mm2(ring), pi * (11 * 11 - 9 * 9), 0.05);
  // A rule beats the presentation attribute; id beats class beats type; style= beats them all.
  const std::string square = "x=\"10\" y=\"10\" width=\"10\" height=\"10\"";
  EXPECT_EQ(filled_mm2("<rect " + square + "/><style>rect { fill: none }</style><rect x=\"50\" y=\"50\" width=\"1\" "
                       "height=\"1\" style=\"fill:black\"/>"),
            1);
  EXPECT_NEAR(filled_mm2("<style>rect { fill: none } .a { fill: black }</style><rect class=\"a\" " + square + "/>"), 100, 1e-6);
  EXPECT_NEAR(filled_mm2("<style>#k { fill: black } .a { fill: none }</style><rect id=\"k\" class=\"a\" " + square + "/>"), 100, 1e-6);
  EXPECT_NEAR(filled_mm2("<style>rect.a { fill: black } .a { fill: none }</style><rect class=\"a\" " + square + "/>"), 100, 1e-6);
  EXPECT_NEAR(filled_mm2("<style>.a { fill: black }</style><rect class=\"a\" style=\"fill:none\" " + square +
                         "/><rect x=\"50\" y=\"50\" width=\"1\" height=\"1\"/>"),
              1, 1e-6);
  // Among equal specificity the later rule wins, whichever class the element names first; comma groups apply
  // to each of their selectors; rules inherit like any property.
  EXPECT_NEAR(filled_mm2("<style>.b { fill: none } .a { fill: black }</style><rect class=\"a b\" " + square + "/>"), 100, 1e-6);
  EXPECT_NEAR(filled_mm2("<style>.a { fill: black } .b { fill: none }</style><rect class=\"a b\" " + square +
                         "/><rect x=\"50\" y=\"50\" width=\"1\" height=\"1\"/>"),
              1, 1e-6);
  EXPECT_NEAR(filled_mm2("<style>/* off */ g.off, #none { fill: none }</style><g class=\"off\"><rect " + square +
                         "/></g><rect id=\"none\" x=\"50\" y=\"50\" width=\"5\" height=\"5\"/><rect width=\"1\" height=\"1\"/>"),
              1, 1e-6);
}

TEST(SvgImport, StyleRulesNotAppliedAreWarnedAtTheirPosition) {
  const Captured c = import_with_warnings(
      svg("<style>\n  .a, g > rect { fill: none }\n  @media print { rect { fill: none } }\n  rect:hover { fill: none }\n"
          "</style>\n<rect class=\"b\" width=\"10\" height=\"10\"/>"));
  ASSERT_EQ(c.warnings.size(), 3u);
  EXPECT_EQ(c.warnings[0].where.line, 3u);
  EXPECT_EQ(c.warnings[0].where.column, 7u);  // at `g > rect`
  EXPECT_NE(c.warnings[0].message.find("'g > rect' is not applied"), std::string::npos);
  EXPECT_EQ(c.warnings[1].where.line, 4u);
  EXPECT_NE(c.warnings[1].message.find("@media"), std::string::npos);
  EXPECT_EQ(c.warnings[2].where.line, 5u);
  EXPECT_NEAR(total_area(c.sets) / 1e6, 100, 1e-6);  // none of those rules applied
  // A bad value inside a rule is an error at that value.
  EXPECT_EQ(error_at(svg("<style>\nrect { fill-rule: sideways }</style><rect width=\"1\" height=\"1\"/>")).substr(0, 5), "3:19 ");
}

TEST(SvgImport, StyleSheetsOfArbitraryTextImportOrFailWithAPosition) {
  // Sheets cut from CSS-like pieces at random: each import succeeds or throws SvgError, never anything else.
  const char* pieces[] = {"rect", ".a", "#b", "*", ",", " ", "{", "}", ";", ":", "fill", "none", "black", "/*", "*/",
                          "@media", ">", "[x]", "\n", "fill-rule", "evenodd", "<!--", "-->", "!important", "stroke"};
  std::uint32_t state = 12345;
  const auto next = [&] { return state = state * 1664525u + 1013904223u; };
  for (int round = 0; round < 300; ++round) {
    std::string css;
    for (int k = 0, n = static_cast<int>(next() % 24); k < n; ++k) css += pieces[next() % std::size(pieces)];
    const std::string text = svg("<style><![CDATA[" + css + "]]></style><rect class=\"a\" id=\"b\" width=\"10\" height=\"10\"/>");
    try {
      drawing::import_svg(text, at_1to1(1000));
    } catch (const SvgError& e) {
      EXPECT_GE(e.where.line, 1u) << css;
    }
  }
}

TEST(SvgImport, MaterialIsClippedToTheViewport) {
  // A 20 x 20 mm square half beyond the left edge and a circle around the bottom-right corner: what a renderer
  // shows is a 10 x 20 mm rectangle and a quarter disc.
  const Captured c = import_with_warnings(svg("<rect x=\"-10\" y=\"10\" width=\"20\" height=\"20\"/><circle cx=\"100\" cy=\"100\" r=\"10\"/>"));
  EXPECT_NEAR(total_area(c.sets) / 1e6, 200 + std::numbers::pi * 100 / 4, 0.05);
  const Bounds b = bounds(c.sets);
  EXPECT_EQ(b.min_x, 0);
  EXPECT_EQ(b.min_y, 0);
  EXPECT_EQ(b.max_x, 100000);
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_NE(c.warnings[0].message.find("beyond the viewport (100 x 100 mm) is clipped"), std::string::npos);
  // Centrelines are cut at the edge too; a drawing inside its viewport is not warned about.
  drawing::ImportOptions centre = at_1to1();
  centre.strokes = drawing::Strokes::centerline;
  const Captured lines = import_with_warnings(
      svg("<rect width=\"10\" height=\"10\"/><path d=\"M50 50 H150\" fill=\"none\" stroke=\"black\"/>"), centre);
  ASSERT_EQ(lines.sets.size(), 2u);
  EXPECT_EQ(bounds({lines.sets[1]}).max_x, 100000);
  EXPECT_EQ(import_with_warnings(svg("<rect width=\"100\" height=\"100\"/>")).warnings.size(), 0u);
}

TEST(SvgImport, ErrorsGiveLineAndColumn) {
  const auto at = [](const std::string& text) {
    const std::string e = error_at(text);
    return e.substr(0, e.find(' '));
  };
  EXPECT_EQ(at("<svg>\n  <path d=\"M0 0 L1 x\"/>\n</svg>"), "2:20");  // the bad byte inside d
  EXPECT_EQ(at("<svg>\n<path d=\"M0 0 L1 1\">\n</svg>"), "3:3");     // mismatched closing tag
  EXPECT_EQ(at("<svg><path d=M0/></svg>"), "1:14");                   // unquoted
  EXPECT_EQ(at("<html/>"), "1:1");
  EXPECT_EQ(at("<svg>\n<g transform=\"scale(2) wobble(1)\"><path d=\"M0 0 L1 1\"/></g></svg>"), "2:24");
  EXPECT_EQ(at("<svg><rect width=\"3furlongs\" height=\"1\"/></svg>"), "1:20");  // at the unit
  EXPECT_EQ(at("<svg><polygon points=\"1 2 3\"/></svg>"), "1:23");
  EXPECT_EQ(at("<svg><path d=\"M0 0h1v1z\" style=\"fill-rule: sideways\"/></svg>"), "1:44");
  EXPECT_EQ(at("<svg viewBox=\"0 0 0 10\"><path d=\"M0 0h1v1z\"/></svg>"), "1:15");
}

TEST(SvgImport, RefusesUseBombsAndDeepNesting) {
  // Each level uses the previous one ten times: 10^7 rectangles if expanded.
  std::string bomb = "<defs><rect id=\"l0\" width=\"1\" height=\"1\"/>";
  for (int level = 1; level <= 7; ++level) {
    bomb += "<g id=\"l" + std::to_string(level) + "\">";
    for (int i = 0; i < 10; ++i) bomb += "<use href=\"#l" + std::to_string(level - 1) + "\"/>";
    bomb += "</g>";
  }
  bomb += "</defs><use href=\"#l7\"/>";
  EXPECT_NE(error_at(svg(bomb)).find("once <use> is expanded"), std::string::npos);
  std::string deep;
  for (int i = 0; i < 300; ++i) deep += "<g>";
  deep += "<rect width=\"1\" height=\"1\"/>";
  for (int i = 0; i < 300; ++i) deep += "</g>";
  EXPECT_NE(error_at(svg(deep)).find("nest more than 256 deep"), std::string::npos);
}

TEST(SvgImport, RefusesBadOptionsAndTooManyPoints) {
  const std::string drawing = svg("<rect width=\"10\" height=\"10\"/>");
  EXPECT_THROW(drawing::import_svg(drawing, {0, 0, 10}), std::invalid_argument);
  EXPECT_THROW(drawing::import_svg(drawing, {10, 1000, 0.5}), std::invalid_argument);  // below one count
  EXPECT_THROW(drawing::import_svg(drawing, {1e6, 1e4, 10}), std::invalid_argument);   // beyond 32-bit counts
  drawing::ImportOptions both{10, 1000, 10};
  both.scale = 2;
  EXPECT_THROW(drawing::import_svg(drawing, both), std::invalid_argument);
  EXPECT_NE(error_at(drawing, {0, 1000, 1, 1000}).find("1000 points"), std::string::npos);
  EXPECT_NE(error_at(svg("<rect width=\"1e9\" height=\"1\"/>")).find("32-bit"), std::string::npos);
}

TEST(SvgImport, ContoursAreSampledAtConstantArcLength) {
  // A circle of radius 40 mm at 0.1 mm: every sample on the circle, spacing equal up to rounding to counts.
  const auto sets = drawing::import_svg(svg("<circle cx=\"50\" cy=\"50\" r=\"40\"/>"), at_1to1(100));
  ASSERT_EQ(sets.size(), 1u);
  const auto& p = sets[0].points;
  const double circumference = 2 * std::numbers::pi * 40;
  EXPECT_EQ(p.size(), static_cast<std::size_t>(std::round(circumference / 0.1)));
  for (std::size_t i = 0; i < p.size(); ++i) {
    const drawing::CountPoint q = p[(i + 1) % p.size()];
    EXPECT_NEAR(std::hypot(p[i].x - 50000.0, p[i].y - 50000.0), 40000, 0.5 + 0.71) << i;  // flattening, rounding
    EXPECT_NEAR(std::hypot(double(q.x) - p[i].x, double(q.y) - p[i].y), circumference / p.size() * 1000, 1.5) << i;
  }
  // A contour shorter than three steps is dropped, with a warning.
  const Captured c = import_with_warnings(svg("<rect width=\"50\" height=\"50\"/><rect x=\"80\" width=\"0.1\" height=\"0.1\"/>"),
                                          at_1to1(1000));
  EXPECT_EQ(c.sets.size(), 1u);
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_NE(c.warnings[0].message.find("shorter than three steps"), std::string::npos);
}

TEST(SvgImport, CsvHasOneRowPerPointWithSetIndexAndRepeatsTheStartOfClosedSets) {
  std::ostringstream out;
  drawing::write_base_csv(out, {{{{1, 2}, {3, 4}, {5, 2}}, true}, {{{5, 6}, {7, 8}}, false}});
  EXPECT_EQ(out.str(), "set,x,y\n0,1,2\n0,3,4\n0,5,2\n0,1,2\n1,5,6\n1,7,8\n");
}

}  // namespace
}  // namespace vepro::drawing
