// Plots: stream CSV reading, runs and levels, projections, the decoded PNG's pixels (path inside its projected
// box, axes, legend colours, run selection, the part outline and what is not cut), the decimation bound, SVG / PDF output and the PNG's size.
#include "export/plot.h"

#include <cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <iterator>
#include <sstream>

namespace vepro::output {
namespace {

namespace fs = std::filesystem;

// A 100 x 100 µm... counts square cut at z=0 (run 1), a rapid up and across, a plunge and a line at z=-50 (run 2).
std::vector<output::StreamPoint> two_runs() {
  return {{0, 0, 0, false},      {100000, 0, 0, false},      {100000, 100000, 0, false}, {0, 100000, 0, false},
          {0, 0, 0, false},      {0, 0, 50000, true},        {200000, 0, 50000, true},   {200000, 0, -50000, false},
          {200000, 100000, -50000, false}};
}

// The PNG decoded by cairo: pixel colour as 0xRRGGBB.
struct Decoded {
  explicit Decoded(const fs::path& png)
      : surface(cairo_image_surface_create_from_png(png.c_str()), cairo_surface_destroy) {}
  bool ok() const { return cairo_surface_status(surface.get()) == CAIRO_STATUS_SUCCESS; }
  int width() const { return cairo_image_surface_get_width(surface.get()); }
  int height() const { return cairo_image_surface_get_height(surface.get()); }
  std::uint32_t at(int x, int y) const {
    const unsigned char* row = cairo_image_surface_get_data(surface.get()) + y * cairo_image_surface_get_stride(surface.get());
    return reinterpret_cast<const std::uint32_t*>(row)[x] & 0xFFFFFF;
  }
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface;
};
int red(std::uint32_t c) { return c >> 16; }
int green(std::uint32_t c) { return (c >> 8) & 0xFF; }
int blue(std::uint32_t c) { return c & 0xFF; }
bool reddish(std::uint32_t c) { return red(c) > 150 && red(c) > green(c) + 80 && red(c) > blue(c) + 80; }
bool bluish(std::uint32_t c) { return blue(c) > 150 && blue(c) > red(c) + 80; }
bool greenish(std::uint32_t c) { return green(c) > 100 && green(c) > red(c) + 60 && green(c) > blue(c) + 20; }
bool dark(std::uint32_t c) { return red(c) < 90 && green(c) < 90 && blue(c) < 90; }
bool path_colour(std::uint32_t c) { return reddish(c) || bluish(c) || greenish(c); }

class PlotFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("vepro_plot_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST(Plot, ReadsStreamColumnsByName) {
  std::istringstream csv("t,x,y,z,plc,rapid\n0,1,2,3,7,0\n1,4,5,6,0,1\n");
  const auto points = output::read_stream_csv(csv);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[1].x, 4);
  EXPECT_EQ(points[1].z, 6);
  EXPECT_TRUE(points[1].rapid);
  EXPECT_EQ(points[0].plc, 7u);
  std::istringstream two_axes("t,y,x,rapid\n0,7,8,0\n");
  const auto p2 = output::read_stream_csv(two_axes);
  EXPECT_EQ(p2[0].x, 8);
  EXPECT_EQ(p2[0].z, 0);
  EXPECT_EQ(p2[0].plc, 0u);
}

TEST(Plot, StreamErrorsNameTheLine) {
  const auto line_of = [](const std::string& text) -> std::size_t {
    std::istringstream in(text);
    try {
      output::read_stream_csv(in);
    } catch (const StreamCsvError& e) {
      return e.line;
    }
    return 0;
  };
  EXPECT_EQ(line_of(""), 1u);
  EXPECT_EQ(line_of("t,x,y,z\n"), 1u);  // no rapid column
  EXPECT_EQ(line_of("t,x,y,rapid\n0,1,2,0\n1,1,x,0\n"), 3u);
  EXPECT_EQ(line_of("t,x,y,rapid\n0,1,2\n"), 2u);
  EXPECT_EQ(line_of("t,x,y,rapid\n0,1,2,3\n"), 2u);  // rapid must be 0 or 1
  EXPECT_EQ(line_of("t,x,y,plc,rapid\n0,1,2,-1,0\n"), 2u);  // plc is unsigned
}

TEST(Plot, PassesAreRetractSeparatedPiecesAndLevelsTheirLowestZ) {
  const output::StreamParts parts = split_parts(two_runs());
  ASSERT_EQ(parts.runs.size(), 2u);
  EXPECT_EQ(parts.runs[0].first, 1u);
  EXPECT_EQ(parts.runs[0].last, 4u);
  EXPECT_EQ(parts.runs[1].first, 7u);
  EXPECT_EQ(parts.runs[1].last, 8u);
  EXPECT_EQ(parts.level_z, (std::vector<float>{0, -50000}));
  EXPECT_EQ(parts.runs[0].level, 1u);
  EXPECT_EQ(parts.runs[1].level, 2u);
  EXPECT_EQ(parts.run_of, (std::vector<std::uint32_t>{0, 1, 1, 1, 1, 0, 0, 2, 2}));
  const auto s = two_runs();
  using enum output::MoveKind;
  EXPECT_EQ(output::move_kinds(s), (std::vector<output::MoveKind>{kRapid, kCut, kCut, kCut, kCut, kRapid, kRapid, kPlunge, kCut}));
  // A descent after a rapid is an entry, level moves inside it too when it goes on down (a Z step rounded to
  // zero); a descent after a rise cuts; one from at least three level moves is an entry (the tool kept down).
  const std::vector<output::StreamPoint> hill{{0, 0, 10, true}, {0, 0, 5, false}, {1, 0, 5, false}, {2, 0, 2, false}, {5, 0, 2, false},
                                      {6, 0, 2, false}, {7, 0, 2, false}, {9, 0, 1, false}, {9, 0, 3, false}, {9, 0, 2, false}};
  EXPECT_EQ(output::move_kinds(hill),
            (std::vector<output::MoveKind>{kRapid, kPlunge, kPlunge, kPlunge, kCut, kCut, kCut, kPlunge, kCut, kCut}));
  const output::StreamFigures f = measure(s, 1000);
  EXPECT_EQ(f.setpoints, 9u);
  EXPECT_DOUBLE_EQ(f.cutting_mm, 400 + 100 + 100);
  EXPECT_DOUBLE_EQ(f.rapid_mm, 50 + 200);
}

TEST_F(PlotFiles, TopViewPngHasThePathInsideItsProjectedBoxAxesAndLegend) {
  const output::Picture picture = project(two_runs(), output::View::kTop);
  EXPECT_EQ(picture.subtitle, "9 setpoints, cutting 600.0 mm, rapid 250.0 mm, 2 runs on 2 levels");
  const fs::path png = dir_ / "top.png";
  output::render(picture, png.string());
  const Decoded image(png);
  ASSERT_TRUE(image.ok());
  ASSERT_EQ(image.width(), 1200);
  ASSERT_EQ(image.height(), 900);
  // The path spans x 0..200 mm, y 0..100 mm; the legend sits in the area's top right corner.
  const drawing::Vec2 lo = picture.pixel({0, 0}), hi = picture.pixel({200, 100});
  const auto legend = [&](int x, int y) { return x > picture.right - 250 && y < picture.top + 90; };
  std::size_t inside = 0, outside = 0;
  for (int y = int(picture.top) + 2; y < int(picture.bottom) - 2; ++y)
    for (int x = int(picture.left) + 2; x < int(picture.right) - 2; ++x) {
      if (!path_colour(image.at(x, y)) || legend(x, y)) continue;
      (x >= lo.x - 3 && x <= hi.x + 3 && y >= hi.y - 3 && y <= lo.y + 3 ? inside : outside)++;
    }
  EXPECT_GT(inside, 1000u);
  EXPECT_EQ(outside, 0u);
  EXPECT_TRUE(reddish(image.at(int(std::lround(picture.pixel({100, 50}).x)), int(std::lround(picture.pixel({100, 50}).y)))));  // right edge
  EXPECT_TRUE(reddish(image.at(int(std::lround(picture.pixel({50, 100}).x)), int(std::lround(picture.pixel({50, 100}).y)))));  // top edge
  EXPECT_TRUE(bluish(image.at(int(std::lround(picture.pixel({150, 0}).x)), int(std::lround(picture.pixel({150, 0}).y)))));    // the rapid
  EXPECT_EQ(image.at(int(picture.pixel({50, 50}).x), int(picture.pixel({50, 50}).y)), 0xFFFFFFu);  // inside the square
  // Axes: the frame's left edge is drawn and tick labels stand left of it and below it.
  std::size_t frame = 0, left_labels = 0, bottom_labels = 0;
  for (int y = int(picture.top) + 5; y < int(picture.bottom) - 5; ++y) frame += dark(image.at(int(picture.left), y));
  for (int y = int(picture.top); y < int(picture.bottom); ++y)
    for (int x = 24; x < int(picture.left) - 8; ++x) left_labels += dark(image.at(x, y));
  for (int y = int(picture.bottom) + 8; y < int(picture.bottom) + 24; ++y)
    for (int x = int(picture.left); x < int(picture.right); ++x) bottom_labels += dark(image.at(x, y));
  EXPECT_GT(frame, std::size_t(picture.bottom - picture.top) * 9 / 10);
  EXPECT_GT(left_labels, 50u);
  EXPECT_GT(bottom_labels, 100u);
  // The legend shows the three kinds, the title is written above the area.
  std::size_t legend_red = 0, legend_blue = 0, legend_green = 0, title = 0;
  for (int y = int(picture.top); y < int(picture.top) + 90; ++y)
    for (int x = int(picture.right) - 250; x < int(picture.right); ++x)
      legend_red += reddish(image.at(x, y)), legend_blue += bluish(image.at(x, y)), legend_green += greenish(image.at(x, y));
  for (int y = 5; y < int(picture.top) - 5; ++y)
    for (int x = 0; x < 600; ++x) title += dark(image.at(x, y));
  EXPECT_GT(legend_red, 40u);
  EXPECT_GT(legend_blue, 40u);
  EXPECT_GT(legend_green, 40u);
  EXPECT_GT(title, 300u);
}

TEST_F(PlotFiles, FrontViewShowsTheRapidLiftAndThePlungeEntry) {
  const output::Picture picture = project(two_runs(), output::View::kFront);
  output::render(picture, (dir_ / "front.png").string());
  const Decoded image(dir_ / "front.png");
  ASSERT_TRUE(image.ok());
  // An antialiased one-pixel line may fall between two pixel centres: the most saturated pixel of the 3 x 3 around.
  const auto near = [&](double u, double v, bool (*is)(std::uint32_t)) {
    const drawing::Vec2 p = picture.pixel({u, v});
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (is(image.at(int(std::lround(p.x)) + dx, int(std::lround(p.y)) + dy))) return true;
    return false;
  };
  EXPECT_TRUE(near(0, 25, bluish));      // the vertical lift at x=0
  EXPECT_TRUE(near(100, 50, bluish));    // across at z=50
  EXPECT_TRUE(near(50, 0, reddish));     // the square seen edge-on at z=0
  EXPECT_TRUE(near(200, -20, greenish));  // the plunge at x=200
  EXPECT_FALSE(near(100, 25, path_colour));  // nothing between
}

TEST_F(PlotFiles, APassOrLevelAloneIsDrawnAndFramed) {
  output::PlotOptions only;
  only.pass = 2;
  const output::Picture picture = project(two_runs(), output::View::kTop, only);
  EXPECT_NE(picture.title.find("run 2 of 2"), std::string::npos);
  EXPECT_NE(picture.subtitle.find("2 setpoints"), std::string::npos);
  output::render(picture, (dir_ / "pass.png").string());
  const Decoded image(dir_ / "pass.png");
  std::size_t red = 0, blue = 0;
  for (int y = int(picture.top) + 2; y < int(picture.bottom) - 2; ++y)
    for (int x = int(picture.left) + 2; x < int(picture.right) - 260; ++x) red += reddish(image.at(x, y)), blue += bluish(image.at(x, y));
  EXPECT_GT(red, 300u);  // the line at x=200 fills the area's height
  EXPECT_EQ(blue, 0u);   // no rapid of the other pass
  output::PlotOptions level;
  level.level = 1;
  EXPECT_NE(output::project(two_runs(), output::View::kTop, level).title.find("level 1 of 2 (Z 0.000 mm)"), std::string::npos);
  output::PlotOptions none;
  none.pass = 3;
  EXPECT_THROW(output::project(two_runs(), output::View::kTop, none), std::invalid_argument);
  EXPECT_THROW(output::project({{0, 0, 0, false}}, output::View::kTop), std::invalid_argument);
}

// The part outline and what no tool could enter, each in its own colour with its legend row, only when given.
TEST_F(PlotFiles, OutlineAndNotCutAreDrawnWithTheirLegendRowsOnlyWhenGiven) {
  output::PlotOptions with;
  with.outline = {{{-10000, -10000, 0}, {110000, -10000, 0}, {110000, 110000, 0}, {-10000, 110000, 0}, {-10000, -10000, 0}}};
  with.not_cut = {{{40000, 40000, 0}, {60000, 40000, 0}, {60000, 60000, 0}, {40000, 40000, 0}}};
  const output::Picture drawn = project(two_runs(), output::View::kTop, with);
  EXPECT_EQ(drawn.outline.size(), 1u);
  EXPECT_NE(drawn.subtitle.find(", 1 outline no tool could enter (not cut)"), std::string::npos) << drawn.subtitle;
  output::render(drawn, (dir_ / "with.svg").string());
  render(output::project(two_runs(), output::View::kTop), (dir_ / "without.svg").string());
  const auto read = [](const fs::path& file) {
    std::ifstream in(file);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string svg_with = read(dir_ / "with.svg"), svg_without = read(dir_ / "without.svg");
  // Strokes in a colour: cairo writes them as stroke:rgb(R%,G%,B%).
  const auto strokes = [](const std::string& svg, output::Colour c) {
    std::size_t n = 0;
    for (std::size_t at = svg.find("stroke:rgb("); at != std::string::npos; at = svg.find("stroke:rgb(", at + 1)) {
      double r = 0, g = 0, b = 0;
      if (std::sscanf(svg.c_str() + at, "stroke:rgb(%lf%%,%lf%%,%lf%%)", &r, &g, &b) != 3) continue;
      n += std::abs(r * 2.55 - c.r) < 1 && std::abs(g * 2.55 - c.g) < 1 && std::abs(b * 2.55 - c.b) < 1;
    }
    return n;
  };
  EXPECT_GE(strokes(svg_with, output::kNotCutColour), 2u);   // the outline and its legend row
  EXPECT_GE(strokes(svg_with, output::kOutlineColour), 2u);
  EXPECT_EQ(strokes(svg_without, output::kNotCutColour), 0u);
  EXPECT_EQ(strokes(svg_without, output::kOutlineColour), 0u);
}

TEST(Plot, DecimationBoundsSegmentsAndKeepsTheShape) {
  std::vector<output::StreamPoint> circle;
  for (int i = 0; i <= 200000; ++i) {
    const double a = 2 * 3.14159265358979 * i / 200000;
    circle.push_back({static_cast<float>(1e5 * std::cos(a)), static_cast<float>(1e5 * std::sin(a)), 0, false});
  }
  output::PlotOptions o;
  o.max_segments = 300;
  const output::Picture picture = project(circle, output::View::kTop, o);
  EXPECT_LE(picture.segments(), 300u);
  EXPECT_GT(picture.segments(), 50u);
  EXPECT_NE(picture.subtitle.find("200,001 setpoints, cutting 628.3 mm, rapid 0.0 mm, 1 run on 1 level"), std::string::npos)
      << picture.subtitle;  // figures of the whole stream, not of the drawn segments
  const drawing::Vec2 centre = picture.pixel({0, 0});
  for (const output::Stroke& s : picture.strokes)
    for (const drawing::Vec2& p : s.points) EXPECT_NEAR(std::hypot(p.x - centre.x, p.y - centre.y), 100 * picture.px_per_mm, 0.01);
  output::PlotOptions fine = o;
  fine.max_segments = 1000000;
  EXPECT_LT(output::project(circle, output::View::kTop, fine).segments(), 2 * 3.1416 * 100 * picture.px_per_mm / 0.5 + 10);  // 0.5 px
}

TEST_F(PlotFiles, SvgPdfAndACompactPngFromTheSameDrawing) {
  // A dense spiral of 400,000 setpoints: the 1200 x 900 PNG stays well under 300 kB.
  std::vector<output::StreamPoint> spiral;
  for (int i = 0; i < 400000; ++i) {
    const double a = i * 2e-4, r = 1000 + 0.2 * i;
    spiral.push_back({static_cast<float>(r * std::cos(a)), static_cast<float>(r * std::sin(a)), 0, i % 50000 == 0});
  }
  output::PlotOptions o;
  o.title = "spiral";
  o.stock = output::Box{{-90, -90, -5}, {90, 90, 0}};
  const output::Picture picture = project(spiral, output::View::kIsometric, o);
  for (const char* ext : {".png", ".svg", ".pdf"}) output::render(picture, (dir_ / (std::string("p") + ext)).string());
  EXPECT_LT(fs::file_size(dir_ / "p.png"), 150000u);
  EXPECT_GT(fs::file_size(dir_ / "p.png"), 5000u);
  std::ifstream svg(dir_ / "p.svg"), pdf(dir_ / "p.pdf");
  std::string svg_head(200, '\0'), pdf_head(5, '\0');
  svg.read(svg_head.data(), 200), pdf.read(pdf_head.data(), 5);
  EXPECT_NE(svg_head.find("<svg"), std::string::npos);
  EXPECT_EQ(pdf_head, "%PDF-");
  EXPECT_TRUE(Decoded(dir_ / "p.png").ok());
  EXPECT_THROW(output::render(picture, (dir_ / "p.bmp").string()), std::runtime_error);
  EXPECT_THROW(output::render(picture, (dir_ / "missing" / "p.png").string()), std::runtime_error);
}

}  // namespace
}  // namespace vepro::output
