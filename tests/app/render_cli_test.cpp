// fuselab render through the binary: the PNG it writes has the size asked for, for the camera view
// and for the overhead view (which keeps the world's aspect: its bounds and a 0.5 m margin).
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "fuselab_process.h"

namespace fuselab::test {
namespace {

// Width and height from a PNG's IHDR chunk (bytes 16–23, big-endian), or {0, 0}.
std::pair<int, int> png_size(const std::string& bytes) {
  if (bytes.size() < 24 || bytes.compare(1, 3, "PNG") != 0) return {0, 0};
  auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
    return static_cast<int>(v);
  };
  return {be32(16), be32(20)};
}

const std::string kWorld = FUSELAB_SOURCE_DIR "/worlds/scenario1.sdf";

TEST(RenderCli, CameraViewHasTheRequestedSize) {
  TempDir dir;
  const Result r = run_fuselab({"render", kWorld, "--pose", "0.5,-3,0", "--width", "160", "--height", "120", "--out", "cam.png"},
                               dir.path(), dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(png_size(slurp(dir.path() / "cam.png")), std::make_pair(160, 120));
}

// Where Mesa's shader cache cannot be made (here under /proc, which takes no folder even from root),
// the render still succeeds and says nothing on stderr: Mesa's "Failed to create … for shader cache"
// line would otherwise stand before FuseLab's own one-line messages.
TEST(RenderCli, AnUnwritableShaderCacheFolderPrintsNothing) {
  TempDir dir;
  ::setenv("XDG_CACHE_HOME", "/proc/fuselab-no-cache", 1);
  const Result r = run_fuselab({"render", kWorld, "--pose", "0.5,-3,0", "--width", "160", "--height", "120", "--out", "cam.png"},
                               dir.path(), dir.path());
  ::unsetenv("XDG_CACHE_HOME");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(png_size(slurp(dir.path() / "cam.png")), std::make_pair(160, 120));
}

TEST(RenderCli, OverheadViewFitsTheRequestedWidthAtTheWorldsAspect) {
  TempDir dir;
  const Result r = run_fuselab({"render", kWorld, "--pose", "0.5,-3,0", "--overhead", "--width", "400", "--out", "top.png"},
                               dir.path(), dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto [w, h] = png_size(slurp(dir.path() / "top.png"));
  EXPECT_NEAR(w, 400, 1);
  // scenario1.sdf's outer walls (0.1 m thick, centred at x = −4.05 and 9.05, y = ±4.15) bound the
  // world to x −4.1 … 9.1, y −4.2 … 4.2: with the 0.5 m margin 14.2 m × 9.4 m
  EXPECT_NEAR(h, 400.0 * 9.4 / 14.2, 2);
}

TEST(RenderCli, OverheadViewWithoutASizeIsFortyPixelsAMetre) {
  TempDir dir;
  const Result r = run_fuselab({"render", kWorld, "--pose", "0.5,-3,0", "--overhead", "--out", "top.png"}, dir.path(), dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto [w, h] = png_size(slurp(dir.path() / "top.png"));
  EXPECT_NEAR(w, 40 * 14.2, 1);
  EXPECT_NEAR(h, 40 * 9.4, 1);
}

}  // namespace
}  // namespace fuselab::test
