// The importer against a real renderer: every drawing imported 1:1 and rasterized must cover what rsvg-convert
// draws (IoU >= 99.5 %), on hand-written drawings (use/symbol, transforms, paint) and on icons from npm packages.
#include "svg_raster.h"


#include <gtest/gtest.h>
#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace vepro::drawing {
namespace {

namespace fs = std::filesystem;

constexpr double kCountsPerMm = 1000;
constexpr int kPixels = 512;  // the larger side of both rasters
constexpr double kMinIoU = 0.995;

std::string read(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

struct Outcome {
  bool accepted = false;
  double iou = 0;
  std::string refusal;  // SvgError message with line:col
  std::size_t warnings = 0;
};

// Imports at 1:1 with a step of 1/2000 of the drawing's size (at least 5 µm), rasterizes both.
Outcome compare(const fs::path& file, const fs::path& scratch) {
  const std::string text = read(file);
  Outcome outcome;
  try {
    const drawing::SvgDrawing drawing = drawing::read_drawing(text, {});
    drawing::ImportOptions options{0, kCountsPerMm, std::max(5.0, 1000 * std::max(drawing.width_mm, drawing.height_mm) / 2000)};
    options.warn = [&](const drawing::SvgWarning&) { ++outcome.warnings; };
    const std::vector<drawing::BaseSet> sets = drawing::import_svg(text, options);
    // An accepted drawing without a viewport size could not be compared: a failure, not a refusal.
    if (!(drawing.width_mm > 0) || !(drawing.height_mm > 0)) {
      ADD_FAILURE() << file << ": imported, but has no viewport size to render at";
      return outcome;
    }
    const double larger = std::max(drawing.width_mm, drawing.height_mm);
    const int w = std::max(1, static_cast<int>(std::lround(kPixels * drawing.width_mm / larger)));
    const int h = std::max(1, static_cast<int>(std::lround(kPixels * drawing.height_mm / larger)));
    const test::Mask ours = test::rasterize(sets, kCountsPerMm, drawing.width_mm, drawing.height_mm, w, h);
    const test::Mask reference = test::render_with_rsvg(file.string(), w, h, scratch.string());
    outcome.accepted = true;
    outcome.iou = test::intersection_over_union(ours, reference);
    // VEPRO_SVG_DIFF_DIR=folder: a PNG per drawing below the bar, red = only rsvg, blue = only ours, grey = both.
    if (const char* dir = std::getenv("VEPRO_SVG_DIFF_DIR"); dir && outcome.iou < (std::getenv("VEPRO_SVG_DIFF_BAR") ? std::atof(std::getenv("VEPRO_SVG_DIFF_BAR")) : kMinIoU)) {
      std::vector<png_byte> rgb(static_cast<std::size_t>(w) * h * 3, 255);
      for (std::size_t i = 0; i < static_cast<std::size_t>(w) * h; ++i)
        if (ours.inside(i) || reference.inside(i)) {
          const bool both = ours.inside(i) == reference.inside(i);
          rgb[3 * i] = both ? 160 : ours.inside(i) ? 0 : 255;
          rgb[3 * i + 1] = both ? 160 : 0;
          rgb[3 * i + 2] = both ? 160 : ours.inside(i) ? 255 : 0;
        }
      png_image image{};
      image.version = PNG_IMAGE_VERSION, image.width = w, image.height = h, image.format = PNG_FORMAT_RGB;
      png_image_write_to_file(&image, (fs::path(dir) / (file.stem().string() + ".png")).c_str(), 0, rgb.data(), 0, nullptr);
    }
  } catch (const SvgError& e) {
    outcome.refusal = std::to_string(e.where.line) + ":" + std::to_string(e.where.column) + ": " + e.what();
  }
  return outcome;
}

struct Summary {
  std::size_t icons = 0, accepted = 0;
  double min_iou = 1, sum_iou = 0;
};

void check(const std::vector<fs::path>& files, const std::string& label) {
  const fs::path scratch = fs::temp_directory_path() / ("vepro_svg_" + std::to_string(::getpid()) + ".png");
  Summary s;
  for (const fs::path& file : files) {
    const Outcome o = compare(file, scratch);
    ++s.icons;
    if (o.accepted) {
      ++s.accepted;
      s.min_iou = std::min(s.min_iou, o.iou);
      s.sum_iou += o.iou;
      EXPECT_GE(o.iou, kMinIoU) << file;
    } else {
      EXPECT_FALSE(o.refusal.empty()) << file;
      std::cout << "refused " << file.string() << ":" << o.refusal << '\n';
    }
  }
  fs::remove(scratch);
  std::cout << std::fixed << std::setprecision(2) << label << ": " << s.icons << " drawings, " << s.accepted
            << " imported, " << s.icons - s.accepted << " refused; IoU min " << 100 * s.min_iou << " %, mean "
            << (s.accepted ? 100 * s.sum_iou / static_cast<double>(s.accepted) : 0) << " %\n";
}

TEST(SvgRenderer, HandWrittenDrawingsMatchRsvg) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(VEPRO_SVG_TEST_DRAWINGS)) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 3u);
  check(files, "hand-written");
}

// The comparison can fail: the same import drawn 1 % too small, or without its islands, misses the bar.
TEST(SvgRenderer, ComparisonCatchesAShrunkImportAndMissingIslands) {
  const fs::path file = fs::path(VEPRO_SVG_TEST_DRAWINGS) / "paint.svg";
  const std::string text = read(file);
  const drawing::SvgDrawing drawing = drawing::read_drawing(text, {});
  std::vector<drawing::BaseSet> sets = drawing::import_svg(text, {0, kCountsPerMm, 20});
  const int w = 512, h = static_cast<int>(std::lround(512 * drawing.height_mm / drawing.width_mm));
  const fs::path scratch = fs::temp_directory_path() / ("vepro_svg_check_" + std::to_string(::getpid()) + ".png");
  const test::Mask reference = test::render_with_rsvg(file.string(), w, h, scratch.string());
  fs::remove(scratch);
  EXPECT_GE(test::intersection_over_union(test::rasterize(sets, kCountsPerMm, drawing.width_mm, drawing.height_mm, w, h), reference), kMinIoU);
  EXPECT_LT(test::intersection_over_union(test::rasterize(sets, kCountsPerMm, drawing.width_mm * 1.01, drawing.height_mm * 1.01, w, h), reference), kMinIoU);
  std::erase_if(sets, [](const drawing::BaseSet& s) {  // the islands: clockwise
    double twice = 0;
    for (std::size_t i = 0, j = s.points.size() - 1; i < s.points.size(); j = i++)
      twice += double(s.points[j].x) * s.points[i].y - double(s.points[i].x) * s.points[j].y;
    return twice < 0;
  });
  EXPECT_LT(test::intersection_over_union(test::rasterize(sets, kCountsPerMm, drawing.width_mm, drawing.height_mm, w, h), reference), kMinIoU);
}

// Every stride-th icon of a package folder in sorted order, plus named ones (transforms, opacity, sprites).
struct Package {
  const char* folder;
  std::size_t stride;
};

class SvgCorpus : public ::testing::TestWithParam<Package> {};

TEST_P(SvgCorpus, IconsMatchRsvg) {
  const fs::path root = VEPRO_CORPUS_DIR;
  const fs::path folder = root / GetParam().folder;
  ASSERT_TRUE(fs::is_directory(folder)) << folder << " is missing: run scripts/fetch-corpus.sh (VEPRO_CORPUS_DIR="
                                        << root << ")";
  std::vector<fs::path> all, chosen;
  for (const auto& entry : fs::directory_iterator(folder))
    if (entry.path().extension() == ".svg") all.push_back(entry.path());
  std::sort(all.begin(), all.end());
  // VEPRO_SVG_CORPUS_OFFSET=k starts at the k-th icon instead: other icons than CI checks, same bar.
  const char* offset = std::getenv("VEPRO_SVG_CORPUS_OFFSET");
  for (std::size_t i = offset ? std::strtoul(offset, nullptr, 10) : 0; i < all.size(); i += GetParam().stride)
    chosen.push_back(all[i]);
  check(chosen, GetParam().folder);
}

INSTANTIATE_TEST_SUITE_P(
    Packages, SvgCorpus,
    ::testing::Values(Package{"tabler_icons/icons/outline", 139}, Package{"tabler_icons/icons/filled", 69},
                      Package{"bootstrap-icons/icons", 70}, Package{"feather-icons/dist/icons", 10},
                      Package{"heroicons/24/outline", 27}, Package{"heroicons/20/solid", 27},
                      Package{"mdi_svg/svg", 300}, Package{"fortawesome_fontawesome-free/svgs/solid", 100},
                      Package{"fortawesome_fontawesome-free/svgs/brands", 61},
                      Package{"fortawesome_fontawesome-free/svgs/regular", 28}, Package{"simple-icons/icons", 140},
                      Package{"primer_octicons/build/svg", 40}),
    [](const auto& info) {
      std::string name = info.param.folder;
      std::replace_if(name.begin(), name.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); }, '_');
      return name;
    });

TEST(SvgCorpusNamed, TransformsOpacityAndSprites) {
  const fs::path root = VEPRO_CORPUS_DIR;
  ASSERT_TRUE(fs::is_directory(root)) << root << " is missing: run scripts/fetch-corpus.sh";
  std::vector<fs::path> files;
  for (const char* f : {"bootstrap-icons/icons/align-top.svg", "bootstrap-icons/icons/opencollective.svg",
                        "tabler_icons/icons/outline/brand-parsinta.svg", "bootstrap-icons/bootstrap-icons.svg",
                        "feather-icons/dist/feather-sprite.svg"})
    files.push_back(root / f);
  check(files, "named");
}

}  // namespace
}  // namespace vepro::drawing
