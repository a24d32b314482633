// Real videos: `drive --video` and `demo --video` encode H.264 MP4s through ffmpeg, and ffprobe, the
// decoder, finds the frames, the size and the duration the run asked for (tools/setup installs ffmpeg).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "fuselab_process.h"

namespace fuselab {
namespace {

using test::run_fuselab;
using test::TempDir;
namespace fs = std::filesystem;
const std::string kSource = FUSELAB_SOURCE_DIR;

// ffprobe's view of the first video stream, every frame decoded (key=value lines).
std::map<std::string, std::string> probe(const fs::path& mp4) {
  const std::string cmd = "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                          "stream=codec_name,pix_fmt,width,height,nb_read_frames,r_frame_rate,duration -of default=nw=1 '" +
                          mp4.string() + "' 2>&1";
  std::map<std::string, std::string> out;
  std::FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return out;
  char line[512];
  while (std::fgets(line, sizeof line, p)) {
    std::string s(line);
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
    const auto eq = s.find('=');
    if (eq != std::string::npos) out[s.substr(0, eq)] = s.substr(eq + 1);
    else out["error"] += s;
  }
  ::pclose(p);
  return out;
}

// A PNG's width and height, from its IHDR chunk (big-endian at bytes 16 and 20).
std::pair<int, int> png_size(const fs::path& png) {
  const std::string b = test::slurp(png);
  EXPECT_GE(b.size(), 24u);
  auto be = [&](std::size_t at) {
    return (static_cast<unsigned char>(b[at]) << 24) | (static_cast<unsigned char>(b[at + 1]) << 16) |
           (static_cast<unsigned char>(b[at + 2]) << 8) | static_cast<unsigned char>(b[at + 3]);
  };
  return {static_cast<int>(be(16)), static_cast<int>(be(20))};
}

TEST(Video, DriveWritesTheFramesTheRunAskedForAtTheSnapshotsSize) {
  TempDir tmp;
  const fs::path mp4 = tmp.path() / "run.mp4";
  const auto r = run_fuselab({"drive", kSource + "/worlds/scenario1.sdf", "--start", "0.6,0,0", "--cmd", "0.3,0.1", "--duration", "3",
                              "--fps", "10", "--video", mp4.string(), "--snapshot-every", "1", "--out", (tmp.path() / "out").string()},
                             tmp.path(), tmp.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto v = probe(mp4);
  ASSERT_EQ(v.count("error"), 0u) << v.at("error");
  EXPECT_EQ(v.at("codec_name"), "h264");
  EXPECT_EQ(v.at("pix_fmt"), "yuv420p");
  EXPECT_EQ(v.at("r_frame_rate"), "10/1");
  // a frame at 0, 0.1, …, 2.9 s before each step and one where the run ended (3 s): 31, played at 10 fps
  EXPECT_EQ(v.at("nb_read_frames"), "31");
  EXPECT_NEAR(std::stod(v.at("duration")), 3.1, 1e-6);
  // the overhead view's size, cut to even sides for yuv420p: the PNG snapshots of the same run
  const auto [w, h] = png_size(tmp.path() / "out/snapshots/t00000.00.png");
  EXPECT_EQ(w, 1000);  // the default --snapshot-width
  EXPECT_EQ(std::stoi(v.at("width")), w - w % 2);
  EXPECT_EQ(std::stoi(v.at("height")), h - h % 2);
  EXPECT_TRUE(fs::exists(tmp.path() / "out/snapshots/t00003.00.png"));  // snapshots every 1 s and at the end
  for (const auto& e : fs::directory_iterator(tmp.path())) EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
}

TEST(Video, SnapshotWidthSetsTheSnapshotsAndTheFramesWidth) {
  TempDir tmp;
  const fs::path mp4 = tmp.path() / "run.mp4";
  const auto r = run_fuselab({"drive", kSource + "/worlds/scenario2.sdf", "--start", "-3,0,0", "--cmd", "0.3,0", "--duration", "1",
                              "--fps", "2", "--video", mp4.string(), "--snapshot-every", "1", "--snapshot-width", "702", "--out",
                              (tmp.path() / "out").string()},
                             tmp.path(), tmp.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // the world's bounds and margin 702 px across; the video the same drawing, an odd last row dropped
  const auto [w, h] = png_size(tmp.path() / "out/snapshots/t00000.00.png");
  EXPECT_EQ(w, 702);
  const auto v = probe(mp4);
  ASSERT_EQ(v.count("error"), 0u) << v.at("error");
  EXPECT_EQ(std::stoi(v.at("width")), 702);
  EXPECT_EQ(std::stoi(v.at("height")), h - h % 2);
}

TEST(Video, DemoFilmsTheWholeDemonstration) {
  TempDir tmp;
  const fs::path mp4 = tmp.path() / "demo.mp4";
  const auto r = run_fuselab({"demo", kSource + "/config/scenario2.yaml", "--demo", "traverse", "--fps", "5", "--video", mp4.string(),
                              "--out", (tmp.path() / "out").string()},
                             tmp.path(), tmp.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json outcome = nlohmann::json::parse(test::slurp(tmp.path() / "out/outcome.json"));
  const double t_end = outcome["duration_s"].get<double>();
  ASSERT_GT(t_end, 5.0);
  // frames at k/5 s for every control tick (0.1 s) before the end, and one at the end
  const long ticks = std::lround(t_end / 0.1);
  long frames = 1;
  for (long k = 0; k < ticks; ++k)
    if (std::fmod(static_cast<double>(k), 2.0) == 0.0) ++frames;
  const auto v = probe(mp4);
  ASSERT_EQ(v.count("error"), 0u) << v.at("error");
  EXPECT_EQ(v.at("codec_name"), "h264");
  EXPECT_EQ(v.at("r_frame_rate"), "5/1");
  EXPECT_EQ(std::stol(v.at("nb_read_frames")), frames) << "demonstration of " << t_end << " s";
  EXPECT_NEAR(std::stod(v.at("duration")), static_cast<double>(frames) / 5.0, 1e-6);
}

TEST(Video, AFrameRateOutOfRangeIsBadInputAndWritesNothing) {
  TempDir tmp;
  const auto r = run_fuselab({"drive", kSource + "/worlds/scenario1.sdf", "--start", "0.6,0,0", "--cmd", "0.3,0", "--duration", "1",
                              "--fps", "0", "--video", (tmp.path() / "x.mp4").string(), "--out", (tmp.path() / "out").string()},
                             tmp.path(), tmp.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "fuselab: --fps: must be in (0, 120]\n");
  EXPECT_FALSE(fs::exists(tmp.path() / "x.mp4"));
  EXPECT_FALSE(fs::exists(tmp.path() / "out"));
}

}  // namespace
}  // namespace fuselab
