#include "render/band_decoder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/rng.h"
#include "render/renderer.h"
#include "world/fiducial_code.h"

namespace fuselab {
namespace {

std::array<std::uint8_t, 3> rgb8(const Rgba& c, double shade = 1.0) {
  return {static_cast<std::uint8_t>(std::lround(255 * c[0] * shade)), static_cast<std::uint8_t>(std::lround(255 * c[1] * shade)),
          static_cast<std::uint8_t>(std::lround(255 * c[2] * shade))};
}

// A synthetic image: grey background, three bands of `band_px` rows each starting at row `top`,
// columns [x0, x1).
Image synthetic(int id, int top, int band_px, int x0 = 60, int x1 = 100) {
  Image img(160, 120, {120, 120, 120});
  const auto bands = fiducial_bands(id);
  for (int k = 0; k < 3; ++k)
    for (int y = top + k * band_px; y < std::min(top + (k + 1) * band_px, img.height); ++y)
      for (int x = x0; x < x1; ++x) {
        const auto c = rgb8(band_color(bands[static_cast<std::size_t>(k)]), 0.5 + 0.5 * (x - x0) / (x1 - x0));
        std::copy(c.begin(), c.end(), img.at(x, y));
      }
  return img;
}

TEST(BandDecoder, ClassifiesShadedBandColoursAndRejectsGreys) {
  for (int b = 0; b < 4; ++b)
    for (double shade : {0.35, 0.6, 1.0}) {
      const auto c = rgb8(band_color(b), shade);
      EXPECT_EQ(classify_band_pixel(c[0], c[1], c[2]), b) << band_color_name(b) << " shade " << shade;
    }
  EXPECT_EQ(classify_band_pixel(128, 128, 128), -1);
  EXPECT_EQ(classify_band_pixel(200, 210, 235), -1);  // sky
  EXPECT_EQ(classify_band_pixel(10, 0, 0), -1);       // too dark
  EXPECT_EQ(classify_band_pixel(220, 120, 20), -1);   // orange: between red and yellow
}

TEST(BandDecoder, ReadsEverySyntheticId) {
  for (int id = 0; id < 64; ++id) {
    const BandReading r = decode_fiducial_bands(synthetic(id, 20, 25), 80);
    ASSERT_TRUE(r.ok) << id << ": " << r.reason;
    EXPECT_EQ(r.id, id);
    EXPECT_EQ(r.top_row, 20);
    EXPECT_EQ(r.bottom_row, 94);
    EXPECT_GE(r.agreement, 0.99);
  }
}

TEST(BandDecoder, RejectsCutOffTooSmallOrWrongHeight) {
  EXPECT_FALSE(decode_fiducial_bands(synthetic(27, 0, 25), 80).ok);   // touches the top edge
  EXPECT_FALSE(decode_fiducial_bands(synthetic(27, 60, 25), 80).ok);  // runs off the bottom
  EXPECT_FALSE(decode_fiducial_bands(synthetic(27, 40, 2), 80).ok);   // 2 px bands
  EXPECT_TRUE(decode_fiducial_bands(synthetic(27, 20, 25), 80, 75.0).ok);
  EXPECT_FALSE(decode_fiducial_bands(synthetic(27, 20, 25), 80, 120.0).ok);  // 75 px seen, 120 expected
}

TEST(BandDecoder, TwoVisibleBandsOfAThreeBandBeaconAreNotReadAsAnId) {
  // Only the bottom 1.6 bands show (the top hidden by a grey occluder): band sizes 0.6 and 1 of a
  // third would need the block to be read as three; the height check rejects it.
  Image img = synthetic(27, 20, 30);
  for (int y = 0; y < 20 + 42; ++y)
    for (int x = 0; x < img.width; ++x) std::fill(img.at(x, y), img.at(x, y) + 3, 90);
  EXPECT_FALSE(decode_fiducial_bands(img, 80, 90.0).ok);
}

// Renders a banded cylinder (radius 0.1 m, bands 0.45 m) straight ahead at `range` and decodes it.
TEST(BandDecoder, RenderedBeaconsAreReadAtOneToEightMetres) {
  Renderer renderer;
  Rng rng(7);
  int tries = 0, right = 0, wrong = 0;
  for (int id = 0; id < 64; ++id)
    for (int d = 1; d <= 8; ++d) {
      SceneItem beacon;
      beacon.geometry.type = GeometryType::kCylinder;
      beacon.geometry.radius = 0.1;
      beacon.geometry.length = 0.45;
      beacon.fiducial_id = id;
      const double range = std::clamp(d + rng.uniform(-0.3, 0.3), 1.0, 8.0);  // the spec: 1 to 8 m
      const double yaw = rng.uniform(-kPi, kPi);
      beacon.X_WG = Eigen::Translation3d(range * std::cos(yaw), range * std::sin(yaw), 0.3);
      SceneItem wall;  // a grey wall behind
      wall.geometry.box_size = {0.2, 4.0, 2.0};
      wall.X_WG = Eigen::Translation3d((range + 1.0) * std::cos(yaw), (range + 1.0) * std::sin(yaw), 1.0) *
                  Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
      // Camera at 0.35 m looking at the bands' middle, zoomed so that they fill ~60% of the height.
      Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
      X_WC.translation() << 0, 0, 0.35;
      const double dist = range - 0.1;
      X_WC.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(std::atan2(0.05, range), Eigen::Vector3d::UnitY()))
                          .toRotationMatrix();
      const double half_v = std::min(std::atan(0.45 / 0.6 / 2 / dist), deg_to_rad(17.0));
      const double hfov = 2 * std::atan(std::tan(half_v) * 4.0 / 3.0);
      CameraView view = CameraView::perspective(X_WC, hfov, 320, 240);
      const Image img = renderer.render({beacon, wall}, view);
      const BandReading r = decode_fiducial_bands(img, 160, view.focal_px() * 0.45 / dist);
      ++tries;
      if (r.ok && r.id == id) ++right;
      if (r.ok && r.id != id) ++wrong;
    }
  EXPECT_EQ(wrong, 0);
  EXPECT_GE(right, 0.99 * tries) << right << " of " << tries;
}

// band_pixel_counts' table reject and memo must give classify_band_pixel's answer for every colour:
// all 2^24 of them, in 1-pixel-high images of 4096 colours (so each column count is one pixel's answer).
void expect_counts_match_classify_for_every_colour(const BandDecoderConfig& cfg) {
  Image img(4096, 1, {0, 0, 0});
  long mismatches = 0, bands = 0;
  for (int r = 0; r < 256; ++r)
    for (int g0 = 0; g0 < 256; g0 += 16) {
      for (int x = 0; x < 4096; ++x) {
        std::uint8_t* p = img.at(x, 0);
        p[0] = static_cast<std::uint8_t>(r);
        p[1] = static_cast<std::uint8_t>(g0 + x / 256);
        p[2] = static_cast<std::uint8_t>(x % 256);
      }
      const std::vector<int> counts = band_pixel_counts(img, cfg);
      ASSERT_EQ(counts.size(), 4096u);
      for (int x = 0; x < 4096; ++x) {
        const std::uint8_t* p = img.at(x, 0);
        const int want = classify_band_pixel(p[0], p[1], p[2], cfg) >= 0 ? 1 : 0;
        mismatches += counts[static_cast<std::size_t>(x)] != want;
        bands += want;
      }
    }
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(bands, 0);  // some colours are bands, some are not: both branches were exercised
  EXPECT_LT(bands, 1L << 24);
}

TEST(BandPixelCounts, SameAsClassifyingEveryPixelForEveryColour) {
  expect_counts_match_classify_for_every_colour(BandDecoderConfig{});
  BandDecoderConfig loose;
  loose.min_brightness = 0;
  loose.min_saturation = 0.1;
  loose.max_color_distance = 0.6;
  loose.color_margin = 0.05;
  expect_counts_match_classify_for_every_colour(loose);
}

TEST(BandPixelCounts, CountsPerColumn) {
  Image img = synthetic(27, 30, 15);  // bands in columns [60, 100), rows [30, 75)
  const std::vector<int> counts = band_pixel_counts(img);
  ASSERT_EQ(static_cast<int>(counts.size()), img.width);
  for (int x = 0; x < img.width; ++x) {
    int want = 0;  // the plain definition: classify every pixel of the column
    for (int y = 0; y < img.height; ++y) want += classify_band_pixel(img.at(x, y)[0], img.at(x, y)[1], img.at(x, y)[2]) >= 0;
    EXPECT_EQ(counts[static_cast<std::size_t>(x)], want) << x;
    if (x < 60 || x >= 100) {
      EXPECT_EQ(want, 0) << x;  // grey background
    }
  }
  EXPECT_GT(counts[80], 40);
  EXPECT_TRUE(band_pixel_counts(Image{}).empty());
}

}  // namespace
}  // namespace fuselab
