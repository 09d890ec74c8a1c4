// The viewer page: display decimation bounds and keeps what the viewer needs, the data block decodes back to the
// stream's kept points, figures, runs and levels.
#include "export/viewer.h"
#include "export/stream_parts.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <sstream>

namespace vepro::output {
namespace {

// A helix going down, with a rapid up and back every 10,000 setpoints.
std::vector<output::StreamPoint> helix(int n) {
  std::vector<output::StreamPoint> s;
  for (int i = 0; i < n; ++i) {
    const double a = i * 1e-3;
    const bool rapid = i % 10000 == 0;
    s.push_back({static_cast<float>(50000 * std::cos(a)), static_cast<float>(50000 * std::sin(a)),
                 static_cast<float>(rapid ? 5000 : -i / 100), rapid, static_cast<std::uint32_t>(i < n / 2 ? 7 : 9)});
  }
  return s;
}

std::vector<std::int64_t> undelta(const std::string& b64, std::size_t stride) {
  const std::string digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string bytes;
  std::uint32_t bits = 0;
  int have = 0;
  for (char c : b64) {
    if (c == '=') break;
    bits = bits << 6 | static_cast<std::uint32_t>(digits.find(c)), have += 6;
    if (have >= 8) bytes += static_cast<char>((bits >> (have - 8)) & 0xFF), have -= 8;
  }
  std::vector<std::int64_t> out;
  for (std::size_t i = 0; i < bytes.size();) {
    std::uint64_t u = 0;
    for (int shift = 0;; shift += 7) {
      const auto b = static_cast<std::uint8_t>(bytes[i++]);
      u |= std::uint64_t(b & 0x7F) << shift;
      if (!(b & 0x80)) break;
    }
    const std::int64_t d = u & 1 ? -static_cast<std::int64_t>(u >> 1) - 1 : static_cast<std::int64_t>(u >> 1);
    out.push_back(out.size() >= stride ? out[out.size() - stride] + d : d);
  }
  return out;
}

TEST(Viewer, DecimationKeepsEveryChangeAndFitsTheBound) {
  const auto stream = helix(100000);
  const output::Decimated all = decimate_for_display(stream, 200000);
  EXPECT_EQ(all.tolerance, 0);
  EXPECT_EQ(all.kept.size(), stream.size());
  const output::Decimated few = decimate_for_display(stream, 3000);
  EXPECT_LE(few.kept.size(), 3000u);
  EXPECT_GT(few.kept.size(), 300u);
  EXPECT_GT(few.tolerance, 0);
  EXPECT_EQ(few.kept.front(), 0u);
  EXPECT_EQ(few.kept.back(), stream.size() - 1);
  const auto kinds = output::move_kinds(stream);
  for (std::size_t i = 1; i + 1 < stream.size(); ++i)
    if (kinds[i] != kinds[i + 1]) EXPECT_TRUE(std::binary_search(few.kept.begin(), few.kept.end(), i)) << i;
  // Between kept points no setpoint lies much farther than the tolerance from the kept chord's start.
  for (std::size_t k = 1; k < few.kept.size(); ++k)
    for (std::size_t i = few.kept[k - 1] + 1; i < few.kept[k]; ++i)
      ASSERT_LT(std::hypot(double(stream[i].x) - stream[few.kept[k - 1]].x, double(stream[i].y) - stream[few.kept[k - 1]].y,
                           double(stream[i].z) - stream[few.kept[k - 1]].z), few.tolerance);
}

TEST(Viewer, DataBlockDecodesToTheKeptPointsAndTheWholeStreamsFigures) {
  const auto stream = helix(50000);
  output::ViewerOptions options;
  options.title = "a</script>b";
  options.max_vertices = 5000;
  options.base = {{{0, 0, 0}, {1000, 0, 0}, {1000, 1000, 0}}};
  options.not_cut = {{{5000, 5000, -100}, {6000, 5000, -100}, {5000, 5000, -100}}};
  std::ostringstream page;
  output::write_viewer(page, stream, options);
  const std::string html = page.str();
  EXPECT_EQ(html.find("a</script>b"), std::string::npos);  // the title can end neither the data block nor <title>
  EXPECT_NE(html.find("<title>a&lt;/script&gt;b: VEPRO tool path</title>"), std::string::npos);
  const std::string open = "<script type=\"application/json\" id=\"vepro-data\">";
  const std::size_t at = html.find(open) + open.size();
  const auto data = nlohmann::json::parse(html.substr(at, html.find("</script>", at) - at));
  EXPECT_EQ(data["title"], "a</script>b");
  EXPECT_EQ(data["setpoints"], 50000);
  const output::Decimated d = decimate_for_display(stream, 5000);
  const auto index = undelta(data["index"], 1), xyz = undelta(data["xyz"], 3);
  ASSERT_EQ(index.size(), d.kept.size());
  ASSERT_EQ(xyz.size(), 3 * d.kept.size());
  for (std::size_t k = 0; k < d.kept.size(); ++k) {
    ASSERT_EQ(index[k], static_cast<std::int64_t>(d.kept[k]));
    ASSERT_EQ(xyz[3 * k], std::llround(stream[d.kept[k]].x));
    ASSERT_EQ(xyz[3 * k + 2], std::llround(stream[d.kept[k]].z));
  }
  const output::StreamFigures f = measure(stream, 1000);
  EXPECT_NEAR(data["figures"]["cuttingMm"].get<double>(), f.cutting_mm, 1e-6 * f.cutting_mm);
  const output::StreamParts parts = split_parts(stream);
  EXPECT_EQ(data["passes"].size(), parts.runs.size());
  EXPECT_EQ(data["levels"].size(), parts.level_z.size());
  EXPECT_EQ(data["plc"], nlohmann::json::parse("[[0,7],[25000,9]]"));
  EXPECT_EQ(undelta(data["base"][0], 3), (std::vector<std::int64_t>{0, 0, 0, 1000, 0, 0, 1000, 1000, 0}));
  ASSERT_EQ(data["notCut"].size(), 1u);
  EXPECT_EQ(undelta(data["notCut"][0], 3), (std::vector<std::int64_t>{5000, 5000, -100, 6000, 5000, -100, 5000, 5000, -100}));
  const auto kinds = output::move_kinds(stream);
  EXPECT_EQ(data["entrySetpoints"], std::count(kinds.begin(), kinds.end(), output::MoveKind::kPlunge));
  EXPECT_EQ(html.find("@THREE@"), std::string::npos);
  EXPECT_NE(html.find("data:text/javascript;base64,"), std::string::npos);
}

TEST(Viewer, BaseCurvesAreReadInTheirPlane) {
  std::istringstream xy("set,x,y\n0,1,2\n0,3,4\n1,5,6\n");
  const auto curves = read_base_curves(xy, -7);
  ASSERT_EQ(curves.size(), 2u);
  EXPECT_EQ(curves[0][1], (std::array<double, 3>{3, 4, -7}));
  std::istringstream xz("set,x,z\n0,1,2\n");
  EXPECT_EQ(read_base_curves(xz, -7)[0][0], (std::array<double, 3>{1, 0, 2}));
  std::istringstream bad("set,x,y\n0,1\n");
  EXPECT_THROW(read_base_curves(bad, 0), std::invalid_argument);
}

}  // namespace
}  // namespace vepro::output
