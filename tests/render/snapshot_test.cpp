#include "render/snapshot.h"

#include <gtest/gtest.h>
#include <string>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <tuple>
#include <utility>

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

// 8-bit colour of an opaque overlay colour, as blending at opacity 1 writes it.
std::array<std::uint8_t, 3> bytes(double r, double g, double b) {
  return {static_cast<std::uint8_t>(std::lround(255 * r)), static_cast<std::uint8_t>(std::lround(255 * g)),
          static_cast<std::uint8_t>(std::lround(255 * b))};
}

// The world [-2, 6] × [-3, 3] at `ppm` pixels a metre; a world point's pixel, worked out here.
struct TopView {
  double ppm;
  OverheadOptions options() const {
    OverheadOptions o;
    o.x_min_m = -2;
    o.x_max_m = 6;
    o.y_min_m = -3;
    o.y_max_m = 3;
    o.px_per_m = ppm;
    return o;
  }
  int col(double x) const { return static_cast<int>(std::floor((x + 2) * ppm)); }
  int row(double y) const { return static_cast<int>(std::floor((3 - y) * ppm)); }
};

// The longest run of pure black (0, 0, 0) pixels along a row of the bottom `rows` rows.
int longest_black_run(const Image& img, int rows) {
  int best = 0;
  for (int y = img.height - rows; y < img.height; ++y) {
    int run = 0;
    for (int x = 0; x < img.width; ++x) {
      run = img.pixel(x, y) == std::array<std::uint8_t, 3>{0, 0, 0} ? run + 1 : 0;
      best = std::max(best, run);
    }
  }
  return best;
}

TEST(Snapshot, StartAndEndRingsGoalAndScaleBarAtTheirPixels) {
  Renderer r;
  const TopView tv{50.0};  // 400 × 300
  SnapshotOverlay ov;
  ov.trajectory_W = {{0, 0}, {1.5, 0.5}, {3, 1}};
  ov.goal = GoalOverlay{{4.0, -1.5}, 0.6};
  const Image plain = overhead_snapshot(r, {}, tv.options(), SnapshotOverlay{});
  const Image img = overhead_snapshot(r, {}, tv.options(), ov);
  ASSERT_EQ(img.width, 400);
  ASSERT_EQ(img.height, 300);
  // rings of radius 0.3 m · 50 + 4 = 19 px (no robot outline given), 3 px wide, around the first and
  // last trajectory points: west, north and south of each centre (the path leaves east)
  const double ring = 0.3 * 50 + 4;
  const auto start = bytes(0.12f, 0.65f, 0.15f), end = bytes(0.8f, 0.0f, 0.4f);
  for (const auto& [x, y, want] : {std::tuple{0.0, 0.0, start}, std::tuple{3.0, 1.0, end}}) {
    const int cx = tv.col(x), cy = tv.row(y), d = static_cast<int>(ring);
    EXPECT_EQ(img.pixel(cx - d, cy), want) << x << ", " << y;
    EXPECT_EQ(img.pixel(cx, cy - d), want) << x << ", " << y;
    EXPECT_EQ(img.pixel(cx, cy + d - 1), want) << x << ", " << y;
    EXPECT_NE(img.pixel(cx - d + 5, cy), want) << "inside the ring";
    EXPECT_NE(img.pixel(cx - d - 4, cy), want) << "outside the ring";
  }
  // the goal: its rim 0.6 m from its centre in the goal colour, the disc inside tinted, outside not
  const auto goal = bytes(0.95f, 0.72f, 0.0f);
  const int gx = tv.col(4.0), gy = tv.row(-1.5);
  EXPECT_EQ(img.pixel(gx - 30, gy), goal);
  EXPECT_EQ(img.pixel(gx, gy + 29), goal);
  EXPECT_NE(img.pixel(gx, gy), plain.pixel(gx, gy));
  EXPECT_EQ(img.pixel(gx - 36, gy), plain.pixel(gx - 36, gy));
  // the scale bar: 1 m at 50 px/m is 50 black pixels in a row (drawn on the plain view too)
  EXPECT_EQ(longest_black_run(plain, 60), 50);
  ov.scale_bar = false;
  EXPECT_EQ(longest_black_run(overhead_snapshot(r, {}, tv.options(), ov), 60), 0);
}

TEST(Snapshot, TheScaleBarIsOneMetreOrTheFirstOf2510ThatIs40PixelsLong) {
  Renderer r;
  for (const auto& [ppm, metres] : {std::pair{50.0, 1.0}, std::pair{120.0, 1.0}, std::pair{25.0, 2.0}, std::pair{10.0, 5.0}}) {
    const TopView tv{ppm};
    const Image img = overhead_snapshot(r, {}, tv.options(), SnapshotOverlay{});
    EXPECT_EQ(longest_black_run(img, 60), static_cast<int>(std::lround(metres * ppm))) << ppm << " px/m";
    EXPECT_EQ(scale_bar_m(ppm), metres);
  }
}

TEST(Snapshot, NothingIsDrawnOverTheRobotsOutline) {
  // a robot at (1, 0) with a 0.4 m outline: rays, arrows, the heading tick and the path start at its edge
  Renderer r;
  const TopView tv{50.0};
  std::vector<SceneItem> scene = {box_at(1, 0, 0.6, 0.6, {0.2f, 0.4f, 0.6f, 1})};
  SnapshotOverlay ov;
  ov.robot_W = Pose2{1, 0, 0};
  ov.robot_radius_m = 0.4;
  ov.trajectory_W = {{-1, 0}, {0, 0}, {1, 0}};
  ov.vectors = {{"avoid", {-1, 0.5}, overlay_color(0)}, {"fused", {1, 0}, {0, 0, 0, 1}}};
  LaserOverlay l;
  l.origin_W = {1.05, 0, 0};
  for (int i = -90; i <= 90; ++i) {
    l.bearing_rad.push_back(i * kPi / 180);
    l.range_m.push_back(2.0);
  }
  ov.laser = l;
  const Image img = overhead_snapshot(r, scene, tv.options(), ov);
  const Image bare = overhead_snapshot(r, scene, tv.options(), [] {
    SnapshotOverlay o;
    o.scale_bar = false;
    return o;
  }());
  // every pixel whose centre is inside the outline is as rendered (the box's flat colour)
  const auto box = bytes(0.2f, 0.4f, 0.6f);
  int inside = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (std::hypot(x + 0.5 - tv.col(1), y + 0.5 - tv.row(0)) < 0.4 * 50 - 1.5) {
        ++inside;
        ASSERT_EQ(img.pixel(x, y), bare.pixel(x, y)) << x << ", " << y;
        if (std::abs(x + 0.5 - tv.col(1)) < 0.3 * 50 - 1 && std::abs(y + 0.5 - tv.row(0)) < 0.3 * 50 - 1) {
          ASSERT_EQ(img.pixel(x, y), box);
        }
      }
  EXPECT_GT(inside, 1000);
  // and the overlays are there outside it: the hit dot of the ray straight ahead, the path behind
  EXPECT_NE(img.pixel(tv.col(3.05), tv.row(0)), bare.pixel(tv.col(3.05), tv.row(0)));
  EXPECT_NE(img.pixel(tv.col(-0.5), tv.row(0)), bare.pixel(tv.col(-0.5), tv.row(0)));
}

TEST(Snapshot, SameInputsSameBytes) {
  Renderer a, b;
  const TopView tv{60.0};
  std::vector<SceneItem> scene = {box_at(4, 0, 0.2, 4, {0.5f, 0.5f, 0.5f, 1})};
  SnapshotOverlay ov;
  ov.robot_W = Pose2{0.5, 0.2, 0.3};
  ov.robot_radius_m = 0.32;
  ov.trajectory_W = {{-1, -1}, {0, 0}, {0.5, 0.2}};
  ov.goal = GoalOverlay{{5, 2}, 0.5};
  ov.vectors = {{"avoid", {-1, 0.3}, overlay_color(0)}};
  ov.title = "same";
  const std::string first = encode_png(overhead_snapshot(a, scene, tv.options(), ov));
  EXPECT_EQ(encode_png(overhead_snapshot(a, scene, tv.options(), ov)), first);
  EXPECT_EQ(encode_png(overhead_snapshot(b, scene, tv.options(), ov)), first);  // another renderer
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

// Up to 256 colours an image is written with a palette (PNG colour type 3), from 257 as RGB (type 2);
// either way every pixel reads back as it was.
TEST(Snapshot, PngHasAPaletteUpTo256ColoursAndIsRgbFrom257) {
  for (const int colours : {1, 2, 255, 256, 257, 4000}) {
    Image img(100, 60, {0, 0, 0});
    std::mt19937 rng(static_cast<unsigned>(colours));
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        // colour k spread over all three channels, so that nearby k differ in every byte
        const int k = (y * img.width + x) < colours ? y * img.width + x : static_cast<int>(rng() % static_cast<unsigned>(colours));
        img.at(x, y)[0] = static_cast<std::uint8_t>(k * 37), img.at(x, y)[1] = static_cast<std::uint8_t>(k >> 3),
        img.at(x, y)[2] = static_cast<std::uint8_t>(k * 11 + (k >> 8));
      }
    const std::string png = encode_png(img);
    ASSERT_GT(png.size(), 26u);
    EXPECT_EQ(static_cast<int>(static_cast<unsigned char>(png[25])), colours <= 256 ? 3 : 2) << colours << " colours";  // IHDR's colour type
    const auto path = std::filesystem::temp_directory_path() / "fuselab_snapshot_test_palette.png";
    write_png(path, img);
    const Image back = read_png(path);
    std::filesystem::remove(path);
    EXPECT_EQ(back.rgb, img.rgb) << colours << " colours";
  }
}

// Runs of one colour of every length from 1 to 11 (the palette indexes a run four pixels at a time),
// across rows of an odd width and up to the last pixel.
TEST(Snapshot, PngPaletteKeepsRunsOfEveryLength) {
  Image img(101, 13, {0, 0, 0});
  const std::size_t n = static_cast<std::size_t>(img.width) * img.height;
  std::size_t i = 0;
  for (int len = 1, k = 0; i < n; len = len % 11 + 1, ++k)
    for (int j = 0; j < len && i < n; ++j, ++i) {
      img.rgb[3 * i] = static_cast<std::uint8_t>(40 * (k % 5)), img.rgb[3 * i + 1] = static_cast<std::uint8_t>(k % 7),
      img.rgb[3 * i + 2] = static_cast<std::uint8_t>(k % 3);
    }
  const auto path = std::filesystem::temp_directory_path() / "fuselab_snapshot_test_runs.png";
  write_png(path, img);
  const Image back = read_png(path);
  std::filesystem::remove(path);
  EXPECT_EQ(static_cast<int>(static_cast<unsigned char>(encode_png(img)[25])), 3);  // a palette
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
