#include "render/snapshot.h"

#include <gtest/gtest.h>
#include <string>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <random>

#include "core/error.h"
#include "render/draw.h"
#include "render/video_writer.h"
#include "support/expect_input_error.h"

namespace fuselab {
namespace {

SceneItem box_at(double x, double y, double sx, double sy, const Rgba& c) {
  SceneItem it;
  it.geometry.box_size = {sx, sy, 0.5};
  it.X_WG.translation() << x, y, 0.25;
  it.color = c;
  return it;
}

TEST(Snapshot, FramesTheSceneAndMapsWorldToPixels) {
  // Boxes spanning x ∈ [-2, 4], y ∈ [-1, 1]; margin 1 → [-3, 5] × [-2, 2] at 25 px/m → 200 × 100.
  std::vector<SceneItem> scene = {box_at(-1.5, 0, 1, 2, {0.5f, 0.5f, 0.5f, 1}), box_at(3.5, 0, 1, 2, {0.5f, 0.5f, 0.5f, 1})};
  OverheadOptions o;
  o.px_per_m = 25;
  const CameraView v = overhead_view(scene, o);
  EXPECT_EQ(v.width, 200);
  EXPECT_EQ(v.height, 100);
  const Vec2 p = overhead_pixel(v, {1.0, 1.0});
  EXPECT_NEAR(p.x, 100.0, 1e-9);
  EXPECT_NEAR(p.y, 25.0, 1e-9);
  o.max_size_px = 100;  // halves the resolution
  EXPECT_EQ(overhead_view(scene, o).width, 100);
}

TEST(Snapshot, DrawsTrajectoryLaserArrowsAndLegend) {
  Renderer r;
  std::vector<SceneItem> scene = {box_at(4, 0, 0.2, 4, {0.5f, 0.5f, 0.5f, 1})};
  OverheadOptions o;
  o.x_min_m = -1;
  o.x_max_m = 5;
  o.y_min_m = -2;
  o.y_max_m = 2;
  o.px_per_m = 50;
  SnapshotOverlay ov;
  ov.robot_W = Pose2{0, 0, 0};
  ov.trajectory_W = {{-1, -1.5}, {0, -1.5}, {1, -1.5}};
  ov.vectors = {{"avoid", {-1, 0}, overlay_color(0)}, {"wander", {0, 1}, overlay_color(1)}};
  LaserOverlay l;
  l.origin_W = {0, 0, 0};
  l.bearing_rad = {0.0};
  l.range_m = {3.9};
  l.color = {1, 0, 1, 1};
  ov.laser = l;
  const Image plain = overhead_snapshot(r, scene, o, SnapshotOverlay{});
  const Image img = overhead_snapshot(r, scene, o, ov);
  ASSERT_EQ(img.width, 300);
  ASSERT_EQ(img.height, 200);
  auto changed = [&](double x_m, double y_m) {
    const int x = static_cast<int>((x_m + 1) * 50), y = static_cast<int>((2 - y_m) * 50);
    return img.pixel(x, y) != plain.pixel(x, y);
  };
  EXPECT_TRUE(changed(0.5, -1.5));   // trajectory
  EXPECT_TRUE(changed(2.0, 0.0));    // laser ray along +x
  EXPECT_TRUE(changed(-0.5, 0.0));   // avoid arrow towards −x
  EXPECT_TRUE(changed(0.0, 0.6));    // wander arrow towards +y
  EXPECT_FALSE(changed(2.5, 1.0));   // untouched floor
  // The laser colour (magenta) is on the ray.
  const auto m = img.pixel(static_cast<int>(3.0 * 50), 100);
  EXPECT_GT(m[0], 200);
  EXPECT_GT(m[2], 200);
  EXPECT_LT(m[1], 60);
  // Legend in the bottom-left corner.
  EXPECT_NE(img.pixel(12, 195 - 12), plain.pixel(12, 195 - 12));
}

TEST(Snapshot, PngRoundTrips) {
  Image img(7, 5, {10, 20, 30});
  img.at(3, 2)[0] = 255;
  const auto path = std::filesystem::temp_directory_path() / "fuselab_snapshot_test.png";
  write_png(path, img);
  const Image back = read_png(path);
  EXPECT_EQ(back.width, 7);
  EXPECT_EQ(back.height, 5);
  EXPECT_EQ(back.rgb, img.rgb);
  std::filesystem::remove(path);
  EXPECT_THROW(Image(0, 5), InputError);
  EXPECT_THROW(Image(5, 5000), InputError);
}

TEST(Snapshot, PngRoundTripsEveryPixelOfALargeImage) {
  // rows of noise, flat runs and gradients, so that the encoder's row filter sees every kind of row
  Image img(568, 376);
  std::mt19937 rng(3);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      for (int k = 0; k < 3; ++k)
        img.at(x, y)[k] = static_cast<std::uint8_t>(y % 3 == 0 ? rng() : y % 3 == 1 ? 40 * k + 7 : (x + 2 * y + 50 * k) % 256);
  const auto path = std::filesystem::temp_directory_path() / "fuselab_snapshot_test_large.png";
  write_png(path, img);
  const Image back = read_png(path);
  std::filesystem::remove(path);
  ASSERT_EQ(back.width, img.width);
  ASSERT_EQ(back.height, img.height);
  EXPECT_EQ(back.rgb, img.rgb);
}

TEST(Snapshot, TextIsDrawn) {
  Image img(60, 10, {255, 255, 255});
  EXPECT_EQ(draw_text(img, 1, 1, "AB1", {0, 0, 0, 1}), 18);
  int dark = 0;
  for (std::size_t i = 0; i < img.rgb.size(); i += 3) dark += img.rgb[i] == 0;
  // Lit pixels of the 5×7 glyphs: 'A' two 6-pixel legs + 3 top + 3 bar = 18; 'B' a 7-pixel stem, three
  // 3-pixel middle columns, a 4-pixel right side = 20; '1' a 7-pixel stem, a 2-pixel flag and foot = 10.
  EXPECT_EQ(dark, 18 + 20 + 10);
}

TEST(VideoWriter, WithoutFfmpegIsAnInputErrorNamingTheFlag) {
  // tools/setup installs ffmpeg: hide it by searching an empty PATH folder, then put PATH back
  const char* old = std::getenv("PATH");
  const std::string saved = old ? old : "";
  const auto empty = std::filesystem::temp_directory_path() / ("fuselab_no_ffmpeg_" + std::to_string(::getpid()));
  std::filesystem::create_directories(empty);
  ::setenv("PATH", empty.c_str(), 1);
  EXPECT_FALSE(VideoWriter::ffmpeg_available());
  EXPECT_INPUT_ERROR(VideoWriter w(std::filesystem::temp_directory_path() / "x.mp4", 64, 48, 10), "--video", 0,
                     "ffmpeg is not installed");
  ::setenv("PATH", saved.c_str(), 1);
  std::filesystem::remove_all(empty);
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::temp_directory_path() / "x.mp4"));
}

}  // namespace
}  // namespace fuselab
