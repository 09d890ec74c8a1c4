// Plots: stream CSV reading, projections, colours by pixel, decimation bound, SVG and PNG output.
#include "cases/plot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <sstream>

namespace vepro::cases {
namespace {

// A square cut at z=0 (red), then a rapid up and across (blue).
std::vector<StreamPoint> square_then_rapid() {
  return {{0, 0, 0, false},     {100, 0, 0, false}, {100, 100, 0, false}, {0, 100, 0, false},
          {0, 0, 0, false},     {0, 0, 50, true},   {200, 0, 50, true}};
}

PlotOptions small() {
  PlotOptions o;
  o.width = 220;
  o.height = 120;
  o.margin = 10;
  return o;
}

TEST(Plot, ReadsStreamColumnsByName) {
  std::istringstream csv("t,x,y,z,plc,rapid\n0,1,2,3,0,0\n1,4,5,6,0,1\n");
  const auto points = read_stream_csv(csv);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[1].x, 4);
  EXPECT_EQ(points[1].z, 6);
  EXPECT_TRUE(points[1].rapid);
  std::istringstream two_axes("t,y,x,rapid\n0,7,8,0\n");
  const auto p2 = read_stream_csv(two_axes);
  EXPECT_EQ(p2[0].x, 8);
  EXPECT_EQ(p2[0].z, 0);
}

TEST(Plot, StreamErrorsNameTheLine) {
  const auto line_of = [](const std::string& text) -> std::size_t {
    std::istringstream in(text);
    try {
      read_stream_csv(in);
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
}

TEST(Plot, TopViewPixelsAreRedWhereCuttingAndBlueWhereRapid) {
  const Image image = rasterize(project(square_then_rapid(), View::kTop, small()));
  // Top view spans x 0..200 and y 0..100: scale 1 px per count into the 200 x 100 inner area at (10,10).
  const auto px = [](int x) { return 10 + x; };
  const auto py = [](int y) { return 110 - y; };
  EXPECT_EQ(image.at(px(100), py(50)), kCutColour);   // right edge
  EXPECT_EQ(image.at(px(50), py(100)), kCutColour);   // top edge
  EXPECT_EQ(image.at(px(0), py(50)), kCutColour);     // left edge
  EXPECT_EQ(image.at(px(150), py(0)), kRapidColour);  // the rapid beyond the square
  EXPECT_EQ(image.at(px(50), py(0)), kRapidColour);   // drawn in stream order: the rapid retraces the bottom edge
  EXPECT_EQ(image.at(px(50), py(50)), Rgb{});        // inside the square: background
}

TEST(Plot, FrontViewShowsTheRapidLift) {
  const Image image = rasterize(project(square_then_rapid(), View::kFront, small()));
  // Front (x, z): spans 200 x 50 counts; scale min(200/200, 100/50) = 1 -> 200 x 50 px, offset (10, 35).
  EXPECT_EQ(image.at(10, 120 - 60), kRapidColour);   // the vertical lift at x=0, z=25
  EXPECT_EQ(image.at(110, 120 - 85), kRapidColour);  // across at z=50
  EXPECT_EQ(image.at(60, 120 - 35), kCutColour);     // the square seen edge-on at z=0
}

TEST(Plot, IsometricViewDrawsBothKinds) {
  const Image image = rasterize(project(square_then_rapid(), View::kIsometric, small()));
  std::size_t red = 0, blue = 0;
  for (const Rgb& p : image.pixels) red += p == kCutColour, blue += p == kRapidColour;
  EXPECT_GT(red, 100u);
  EXPECT_GT(blue, 50u);
}

TEST(Plot, DecimationBoundsSegmentsAndKeepsTheShape) {
  std::vector<StreamPoint> circle;
  for (int i = 0; i <= 200000; ++i) {
    const double a = 2 * 3.14159265358979 * i / 200000;
    circle.push_back({static_cast<float>(1e5 * std::cos(a)), static_cast<float>(1e5 * std::sin(a)), 0, false});
  }
  PlotOptions o = small();
  o.width = o.height = 400;
  o.max_segments = 300;
  const Picture picture = project(circle, View::kTop, o);
  EXPECT_LE(picture.segments(), 300u);
  EXPECT_GT(picture.segments(), 50u);
  for (const Stroke& s : picture.strokes)
    for (const Vec2& p : s.points) EXPECT_NEAR(std::hypot(p.x - 200, p.y - 200), 190, 0.01);  // on the circle
  PlotOptions fine = o;
  fine.max_segments = 1000000;
  const std::size_t undecimated_bound = project(circle, View::kTop, fine).segments();
  EXPECT_LT(undecimated_bound, 5000u);  // 0.5 px tolerance: about 2 * pi * 190 / 0.5 segments
}

TEST(Plot, SvgHasOnePolylinePerStrokeInTheRightColours) {
  const std::string svg = to_svg(project(square_then_rapid(), View::kTop, small()));
  EXPECT_NE(svg.find("stroke=\"#ff0000\""), std::string::npos);
  EXPECT_NE(svg.find("stroke=\"#0000ff\""), std::string::npos);
  std::size_t polylines = 0;
  for (std::size_t at = svg.find("<polyline"); at != std::string::npos; at = svg.find("<polyline", at + 1)) ++polylines;
  EXPECT_EQ(polylines, 2u);
}

// Reads back a PNG of stored deflate blocks: the chunk CRCs and the pixel bytes.
TEST(Plot, PngRoundTripsThroughStoredBlocks) {
  Image image(300, 80);  // 300*3+1 bytes per row * 80 rows: more than one 65535-byte stored block
  image.at(5, 7) = kCutColour;
  image.at(299, 79) = kRapidColour;
  std::ostringstream out;
  write_png(out, image);
  const std::string png = out.str();
  ASSERT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  const auto be32 = [&](std::size_t at) {
    return (std::uint32_t(std::uint8_t(png[at])) << 24) | (std::uint32_t(std::uint8_t(png[at + 1])) << 16) |
           (std::uint32_t(std::uint8_t(png[at + 2])) << 8) | std::uint32_t(std::uint8_t(png[at + 3]));
  };
  std::string idat;
  std::vector<std::string> types;
  for (std::size_t at = 8; at < png.size();) {
    const std::uint32_t length = be32(at);
    const std::string type = png.substr(at + 4, 4);
    types.push_back(type);
    EXPECT_EQ(be32(at + 8 + length), crc32(reinterpret_cast<const std::uint8_t*>(png.data() + at + 4), length + 4)) << type;
    if (type == "IHDR") {
      EXPECT_EQ(be32(at + 8), 300u);
      EXPECT_EQ(be32(at + 12), 80u);
    }
    if (type == "IDAT") idat += png.substr(at + 8, length);
    at += 12 + length;
  }
  EXPECT_EQ(types, (std::vector<std::string>{"IHDR", "IDAT", "IEND"}));
  std::string raw;
  std::size_t pos = 2;  // zlib header
  while (true) {
    const bool last = idat[pos] & 1;
    const std::size_t n = std::uint8_t(idat[pos + 1]) | (std::uint8_t(idat[pos + 2]) << 8);
    EXPECT_EQ(n ^ 0xFFFF, std::size_t(std::uint8_t(idat[pos + 3]) | (std::uint8_t(idat[pos + 4]) << 8)));
    raw += idat.substr(pos + 5, n);
    pos += 5 + n;
    if (last) break;
  }
  ASSERT_EQ(raw.size(), 80u * (1 + 300 * 3));
  const auto pixel = [&](int x, int y) {
    const std::size_t at = y * (1 + 300 * 3) + 1 + x * 3;
    return Rgb{std::uint8_t(raw[at]), std::uint8_t(raw[at + 1]), std::uint8_t(raw[at + 2])};
  };
  EXPECT_EQ(pixel(5, 7), kCutColour);
  EXPECT_EQ(pixel(299, 79), kRapidColour);
  EXPECT_EQ(pixel(0, 0), Rgb{});
  EXPECT_EQ(crc32(reinterpret_cast<const std::uint8_t*>("123456789"), 9), 0xCBF43926u);  // the standard check value
}

}  // namespace
}  // namespace vepro::cases
