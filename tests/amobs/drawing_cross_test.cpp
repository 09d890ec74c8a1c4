// Dense polylines from public drawings (chords, 5 µm resampling, whole counts) against Clipper: every loop there.
#include "amobs/amobs.h"
#include "drawing.h"
#include "reference.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace vepro::amobs {
namespace {

namespace fs = std::filesystem;

std::string corpus() {
  const std::string dir = VEPRO_CORPUS_DIR;
  if (!fs::is_directory(dir + "/mdi_svg"))
    ADD_FAILURE() << "drawing corpus missing at " << dir << ": run scripts/fetch-corpus.sh (VEPRO_CORPUS_DIR names it)";
  return dir;
}

constexpr double kSize = 200'000;  // 200 mm in counts (µm)
constexpr int kChords = 64;        // per Bézier or arc, as a CAM export flattens them
constexpr double kStep = 5;        // a sample every 5 µm along the chords

// Ours on the samples against Clipper's on the chords (the samples lie within 0.71 counts of them): the same
// number of loops, all closed, symmetric Hausdorff <= 10 µm.
void expect_drawing_matches(const test::Drawing& d, double r, const std::string& what) {
  const std::vector<Polyline> ours = offset(d.samples, r);
  const std::vector<Polyline> reference = test::clipper_offset(d.chords, r);
  EXPECT_EQ(ours.size(), reference.size()) << what << ", r = " << r;
  for (const Polyline& c : ours) EXPECT_TRUE(c.closed) << what << ", r = " << r;
  EXPECT_LE(test::hausdorff(ours, reference), 10.0) << what << ", r = " << r;
}

// `per_folder` drawings spread evenly over each folder's sorted files (the next readable one where the
// reader refuses a file: transforms, basic shapes).
std::vector<std::pair<std::string, test::Drawing>> drawings(int per_folder, double size) {
  const std::string root = corpus();
  std::vector<std::pair<std::string, test::Drawing>> out;
  for (const char* folder : {"mdi_svg/svg", "simple-icons/icons", "bootstrap-icons/icons",
                             "fortawesome_fontawesome-free/svgs/solid"}) {
    std::vector<std::string> files;
    for (const auto& entry : fs::directory_iterator(root + "/" + folder))
      if (entry.path().extension() == ".svg") files.push_back(entry.path().string());
    std::sort(files.begin(), files.end());
    if (files.empty()) continue;
    const std::size_t stride = std::max<std::size_t>(1, files.size() / static_cast<std::size_t>(per_folder));
    int taken = 0;
    for (std::size_t i = 0; i < files.size() && taken < per_folder; ++i) {
      if (i < static_cast<std::size_t>(taken) * stride) continue;
      try {
        test::Drawing d = test::prepare_drawing(test::read_text(files[i]), size, kChords, kStep);
        if (d.samples.empty()) continue;
        out.emplace_back(fs::path(files[i]).filename().string(), std::move(d));
        ++taken;
      } catch (const std::exception&) {
        // refused by the reader: the next file stands in
      }
    }
  }
  return out;
}

// The phone-handset icon (handset, body, ring, dial disc): the body's loop went missing at these radii.
TEST(DrawingCross, PhoneHandset) {
  const test::Drawing d = test::prepare_drawing(test::read_text(corpus() + "/mdi_svg/svg/phone-classic.svg"), kSize,
                                                kChords, kStep);
  ASSERT_EQ(d.samples.size(), 4u);
  for (double r : {-500.0, -1000.0, -2000.0, -3000.0, 2000.0}) expect_drawing_matches(d, r, "phone-classic");
}

// Drawings imported at a 100 µm step and rounded (issue 18's heart and cog): long chords whose directions wobble
// with the rounding, which the engine simplifies within 3ε/4 (docs/design/amobs.md, Method 1). Ours and Clipper's on the
// same samples, out to the radii where the wobble folded the raw offsets (and cost up to 0.6 s).
TEST(DrawingCross, ImportedAtCoarseStep) {
  const std::string mdi = corpus() + "/mdi_svg/svg/";
  const std::vector<Polyline> heart = test::imported(mdi + "heart.svg", 100, 100);
  for (double r : {-1000.0, -5000.0, -17000.0, -22680.0}) test::expect_matches_clipper(heart, r, "heart 100 mm");
  const std::vector<Polyline> cog = test::imported(mdi + "cog.svg", 150, 100);
  for (double r : {-1000.0, -8000.0, -20600.0}) test::expect_matches_clipper(cog, r, "cog 150 mm");
}

// A few drawings at a smaller scale (fast, also under the sanitizers).
TEST(DrawingCross, SmallDrawings) {
  for (const auto& [name, d] : drawings(3, 40'000))
    for (double r : {-300.0, -1500.0, 800.0}) expect_drawing_matches(d, r, name);
}

// 52 drawings at 200 mm.
TEST(DrawingCross, FiftyDrawings) {
  const auto all = drawings(13, kSize);
  ASSERT_GE(all.size(), 50u);
  for (const auto& [name, d] : all)
    for (double r : {-500.0, -2000.0, 2000.0}) expect_drawing_matches(d, r, name);
}

}  // namespace
}  // namespace vepro::amobs
