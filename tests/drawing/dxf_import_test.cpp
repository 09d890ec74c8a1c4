// DXF import: ezdxf-written parts against their SVG twins (area and outline), units, layers, chaining, the reader
// chosen by content, and malformed files refused with their line.
#include "drawing/drawing_import.h"
#include "drawing/dxf_geometry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

namespace vepro::drawing {
namespace {

std::string twin(const std::string& name) {
  std::ifstream in(std::string(VEPRO_DXF_TWINS) + "/" + name);
  EXPECT_TRUE(in) << "missing " << name << " (written by tests/drawing/dxf/make_twins.py)";
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

ImportOptions at_1to1(double step_um = 250) { return {0, 1000, step_um}; }

double area(const BaseSet& s) {  // counts², positive counter-clockwise
  double twice = 0;
  for (std::size_t i = 0, j = s.points.size() - 1; i < s.points.size(); j = i++)
    twice += double(s.points[j].x) * s.points[i].y - double(s.points[i].x) * s.points[j].y;
  return twice / 2;
}

double total_area(const std::vector<BaseSet>& sets) {
  double a = 0;
  for (const auto& s : sets) a += area(s);
  return a;
}

double distance_to(const BaseSet& s, CountPoint p) {  // to the closed polyline, counts
  double best = INFINITY;
  for (std::size_t i = 0, j = s.points.size() - 1; i < s.points.size(); j = i++) {
    const double ax = s.points[j].x, ay = s.points[j].y, bx = s.points[i].x - ax, by = s.points[i].y - ay;
    const double len2 = bx * bx + by * by;
    const double t = len2 > 0 ? std::clamp(((p.x - ax) * bx + (p.y - ay) * by) / len2, 0.0, 1.0) : 0;
    best = std::min(best, std::hypot(p.x - ax - t * bx, p.y - ay - t * by));
  }
  return best;
}

// Farthest any point of `a`'s sets lies from the nearest set of `b`, counts.
double one_sided_distance(const std::vector<BaseSet>& a, const std::vector<BaseSet>& b) {
  double worst = 0;
  for (const auto& s : a)
    for (const CountPoint& p : s.points) {
      double nearest = INFINITY;
      for (const auto& t : b) nearest = std::min(nearest, distance_to(t, p));
      worst = std::max(worst, nearest);
    }
  return worst;
}

struct Imported {
  std::vector<BaseSet> sets;
  std::vector<std::string> warnings;
};
Imported import(const std::string& text, ImportOptions options = at_1to1()) {
  Imported r;
  options.warn = [&](const SvgWarning& w) { r.warnings.push_back(std::to_string(w.where.line) + ": " + w.message); };
  r.sets = import_drawing(text, options);
  return r;
}

bool any_warning(const Imported& r, const std::string& part) {
  return std::any_of(r.warnings.begin(), r.warnings.end(), [&](const std::string& w) { return w.find(part) != std::string::npos; });
}

// The DXF and its SVG twin give the same sets: as many, the same signed area per set and in all, each outline
// within `within` counts of the other's (sampling at `step_um` cuts a right-angled corner by up to step/(2√2)).
void expect_twins(const std::string& name, double step_um = 250, double within = 20) {
  SCOPED_TRACE(name);
  const Imported dxf = import(twin(name + ".dxf"), at_1to1(step_um)), svg = import(twin(name + ".svg"), at_1to1(step_um));
  ASSERT_EQ(dxf.sets.size(), svg.sets.size());
  const double total = total_area(svg.sets);
  EXPECT_GT(total, 0);
  EXPECT_NEAR(total_area(dxf.sets), total, 1e-4 * total);
  for (const auto& s : dxf.sets) {
    ASSERT_TRUE(s.closed);
    // the twin's set that this one lies on
    const auto same = std::min_element(svg.sets.begin(), svg.sets.end(), [&](const BaseSet& x, const BaseSet& y) {
      return distance_to(x, s.points.front()) < distance_to(y, s.points.front());
    });
    EXPECT_NEAR(area(s), area(*same), 2e-4 * std::fabs(area(*same)) + 1000);
  }
  EXPECT_LT(one_sided_distance(dxf.sets, svg.sets), within);
  EXPECT_LT(one_sided_distance(svg.sets, dxf.sets), within);
}

TEST(DxfImport, LooseLinesBulgesCirclesAndIslandsMatchTheSvgTwin) { expect_twins("plate"); }
TEST(DxfImport, EllipsesAndNurbsSplinesMatchTheSvgTwin) { expect_twins("curves", 50); }  // it has corners
TEST(DxfImport, NestedRotatedScaledMirroredAndArrayedBlocksMatchTheSvgTwin) { expect_twins("blocks"); }
TEST(DxfImport, InchCentimetreMetreAndUnitlessDrawingsComeOutInMillimetres) {
  for (const char* name : {"units_in", "units_cm", "units_m", "units_none"}) expect_twins(name);
  EXPECT_TRUE(any_warning(import(twin("units_none.dxf")), "no units ($INSUNITS 0, unitless): read as millimetres"));
  EXPECT_FALSE(any_warning(import(twin("units_in.dxf")), "$INSUNITS"));
}

TEST(DxfImport, PlateOutlinesAreCounterClockwiseOutersAndClockwiseIslands) {
  const Imported r = import(twin("plate.dxf"));
  // plate, circle hole, the square island in it, slot: 120*80 - pi*12^2 + 8^2 - (30*16 + pi*8^2) mm²
  ASSERT_EQ(r.sets.size(), 4u);
  const double mm2 = 120.0 * 80 - std::numbers::pi * 144 + 64 - (480 + std::numbers::pi * 64);
  EXPECT_NEAR(total_area(r.sets) / 1e6, mm2, 0.2);  // the holes' samples lie on them, their chords inside
  int outers = 0, islands = 0;
  for (const auto& s : r.sets) (area(s) > 0 ? outers : islands)++;
  EXPECT_EQ(outers, 2);  // the plate and the island in the hole
  EXPECT_EQ(islands, 2);
  EXPECT_TRUE(any_warning(r, "open outline from (5, 5) to (15, 5) mm"));
  EXPECT_TRUE(any_warning(r, "layer \"FROZEN\" is frozen"));
  EXPECT_TRUE(any_warning(r, "layer \"HIDDEN\" is off"));
  EXPECT_TRUE(any_warning(r, "TEXT"));
}

TEST(DxfImport, ChainingToleranceDecidesWhetherAGapCloses) {
  ImportOptions tight = at_1to1();
  tight.chain_tolerance_mm = 0.001;  // the plate's left LINE stops 4 µm short of the bottom one
  const Imported r = import(twin("plate.dxf"), tight);
  EXPECT_TRUE(any_warning(r, "open outline"));
  EXPECT_EQ(r.sets.size(), 3u);  // the plate outline is open now: only the holes and the island remain
}

TEST(DxfImport, TheReaderIsChosenByContent) {
  EXPECT_EQ(detect_format(twin("plate.dxf")), DrawingFormat::dxf);
  EXPECT_EQ(detect_format(twin("plate.svg")), DrawingFormat::svg);
  EXPECT_EQ(detect_format("999\nwritten by hand\n  0\nSECTION\n"), DrawingFormat::dxf);
  EXPECT_EQ(detect_format("AutoCAD Binary DXF\r\n\x1a"), DrawingFormat::binary_dxf);
  EXPECT_EQ(detect_format("set,x,y\n"), DrawingFormat::unknown);
}

// An R12-style file (no handles) of the given entity group pairs.
std::string r12(const std::string& entities, const std::string& header = "") {
  return "0\nSECTION\n2\nHEADER\n" + header + "0\nENDSEC\n0\nSECTION\n2\nENTITIES\n" + entities + "0\nENDSEC\n0\nEOF\n";
}
std::string line(double x1, double y1, double x2, double y2) {
  std::ostringstream s;
  s << "0\nLINE\n8\n0\n10\n" << x1 << "\n20\n" << y1 << "\n11\n" << x2 << "\n21\n" << y2 << "\n";
  return s.str();
}

std::string error_of(const std::string& text) {
  try {
    import_drawing(text, at_1to1());
  } catch (const SvgError& e) {
    return std::to_string(e.where.line) + ": " + e.what();
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return {};
}

TEST(DxfImport, AHandWrittenTriangleOfLinesInAnyDirectionCloses) {
  const std::string text = r12(line(0, 0, 10, 0) + line(0, 10, 10, 0) + line(0, 0, 0, 10), "9\n$INSUNITS\n70\n4\n");
  const Imported r = import(text);
  ASSERT_EQ(r.sets.size(), 1u);
  EXPECT_NEAR(area(r.sets[0]) / 1e6, 50, 0.01);
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
  EXPECT_EQ(import("\xEF\xBB\xBF" + text).sets.size(), 1u);  // after a byte-order mark too
}

TEST(DxfImport, MalformedFilesAreRefusedWithTheirLine) {
  // a coordinate that is no number, on line 16 of the file
  std::string bad = r12(line(0, 0, 10, 0));
  bad.replace(bad.find("10\n0\n"), 5, "10\nabc\n");
  EXPECT_EQ(error_of(bad).substr(0, 4), "16: ");
  // a group code that is no number
  EXPECT_EQ(error_of(r12("0\nLINE\n8\n0\nxx\n1\n")).substr(0, 4), "15: ");
  // a group code without its value at the end of the file
  EXPECT_NE(error_of("0\nSECTION\n2\nENTITIES\n0\nLINE\n10").find("no value"), std::string::npos);
  // an INSERT of a block that does not exist
  EXPECT_NE(error_of(r12("0\nINSERT\n8\n0\n2\nNOPE\n10\n0\n20\n0\n")).find("block \"NOPE\", which the file does not define"),
            std::string::npos);
  // units no part is drawn in
  EXPECT_NE(error_of(r12(line(0, 0, 1, 1), "9\n$INSUNITS\n70\n16\n")).find("$INSUNITS 16"), std::string::npos);
  // only an open line
  EXPECT_NE(error_of(r12(line(0, 0, 1, 1))).find("no closed one"), std::string::npos);
  EXPECT_NE(error_of("AutoCAD Binary DXF\r\n\x1a").find("ASCII DXF"), std::string::npos);
  // an arc ending 1e300 degrees on (the fuzzer's: no loop of whole turns), a group code of 40 digits
  try {
    const auto sets = import_drawing(r12("0\nARC\n8\n0\n10\n0\n20\n0\n40\n1\n50\n0\n51\n1e300\n"), at_1to1());
    for (const auto& set : sets) EXPECT_GE(set.points.size(), 3u);
  } catch (const SvgError& e) {
    EXPECT_NE(std::string(e.what()).find("no closed one"), std::string::npos) << e.what();
  }
  EXPECT_NE(error_of(r12("0\nLINE\n8\n0\n2888888888888888888888888888888888888888\n1\n")).find("group code"), std::string::npos);
}

TEST(DxfImport, TruncatedFilesGiveAnErrorOrAResultNeverACrash) {
  const std::string whole = twin("blocks.dxf");
  for (std::size_t cut = 0; cut < whole.size(); cut += whole.size() / 97 + 1) {
    try {
      import_drawing(whole.substr(0, cut), at_1to1());
    } catch (const SvgError& e) {
      EXPECT_GE(e.where.line, 1u);
      EXPECT_FALSE(std::string(e.what()).empty());
    }
  }
}

TEST(DxfGeometry, NurbsCircleStaysOnTheCircleAndBadSplinesAreNamed) {
  dxf::Nurbs circle;
  circle.degree = 2;
  const double w = std::sqrt(0.5);
  circle.points = {{5, 0}, {5, 5}, {0, 5}, {-5, 5}, {-5, 0}, {-5, -5}, {0, -5}, {5, -5}, {5, 0}};
  circle.weights = {1, w, 1, w, 1, w, 1, w, 1};
  circle.knots = {0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 4};
  ASSERT_EQ(dxf::nurbs_problem(circle), "");
  const Polyline line = dxf::nurbs_points(circle, 1e-4, 100000);
  EXPECT_GT(line.size(), 50u);
  for (Vec2 p : line) EXPECT_NEAR(std::hypot(p.x, p.y), 5, 1e-9);
  for (std::size_t i = 1; i < line.size(); ++i) {  // chords within the tolerance: sagitta r (1 - cos(a/2))
    const Vec2 m = 0.5 * (line[i - 1] + line[i]);
    EXPECT_LT(5 - std::hypot(m.x, m.y), 1.01e-4);
  }
  circle.knots.pop_back();
  EXPECT_NE(dxf::nurbs_problem(circle).find("11 knots for 9 control points"), std::string::npos);
}

}  // namespace
}  // namespace vepro::drawing
