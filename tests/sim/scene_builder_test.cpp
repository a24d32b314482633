// Overhead snapshots of a simulation: the Pioneer is drawn in its meshes' material colours (the URDF
// gives none), found at the pixels an orthographic top view of known scale puts its links at; the
// goal and the PTZ camera's frame (camera mode) are drawn.
#include "sim/scene_builder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "core/angles.h"
#include "robot/robot_model.h"
#include "sim/robot_config.h"
#include "support/test_worlds.h"
#include "world/sdf_loader.h"

namespace fuselab {
namespace {

using test::wall_between;

const std::string kSrc = FUSELAB_SOURCE_DIR;

// The diffuse colour of an OBJ material file, read here from its `Kd` line (not through assimp).
std::array<double, 3> mtl_kd(const std::string& name) {
  std::ifstream in(kSrc + "/models/pioneer3dx/meshes/" + name + ".mtl");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("Kd ", 0) == 0) {
      std::istringstream s(line.substr(3));
      std::array<double, 3> kd{};
      s >> kd[0] >> kd[1] >> kd[2];
      return kd;
    }
  ADD_FAILURE() << "no Kd in " << name << ".mtl";
  return {};
}

// An 8-bit channel matches a colour in [0, 1] when it is its round-to-nearest (what GL's float →
// normalised 8-bit conversion gives in flat shading, the colour reaching the shader as a float, so
// within 1e-5 of 255·c); either neighbour where 255·c is within 1e-4 of a half.
bool channel_is(int v, double c) {
  const double x = 255.0 * c;
  if (std::abs(x - std::floor(x) - 0.5) < 1e-4) return v == static_cast<int>(std::floor(x)) || v == static_cast<int>(std::ceil(x));
  return v == static_cast<int>(std::lround(x));
}

::testing::AssertionResult color_is(const std::array<std::uint8_t, 3>& px, const std::array<double, 3>& c, const char* what) {
  for (int k = 0; k < 3; ++k)
    if (!channel_is(px[static_cast<std::size_t>(k)], c[static_cast<std::size_t>(k)]))
      return ::testing::AssertionFailure() << what << ": pixel (" << int(px[0]) << ", " << int(px[1]) << ", " << int(px[2])
                                           << "), expected 255 × (" << c[0] << ", " << c[1] << ", " << c[2] << ")";
  return ::testing::AssertionSuccess();
}

// A room whose walls' centre lines run along x = ±2, y = ±1.5, 0.1 m thick: bounds x ±2.05, y ±1.55.
WorldDesc room() {
  WorldDesc w;
  w.models.push_back(wall_between("n", -2, 1.5, 2, 1.5));
  w.models.push_back(wall_between("s", -2, -1.5, 2, -1.5));
  w.models.push_back(wall_between("w", -2, -1.5, -2, 1.5));
  w.models.push_back(wall_between("e", 2, -1.5, 2, 1.5));
  return w;
}

constexpr double kPpm = 300.0;  // pixels a metre
// The view: the world's bounds and the 0.5 m margin overhead_snapshot_of puts around them.
constexpr double kXMin = -2.05 - 0.5, kYMax = 1.55 + 0.5;

// The pixel an orthographic top view of kPpm pixels a metre, x right and y up, puts a point of R at.
std::array<std::uint8_t, 3> pixel_of(const Image& img, const Pose2& X_WR, Vec2 p_R) {
  const Vec2 p = X_WR.transform_point(p_R);
  const int col = static_cast<int>(std::floor((p.x - kXMin) * kPpm)), row = static_cast<int>(std::floor((kYMax - p.y) * kPpm));
  return img.pixel(col, row);
}

struct Rig {
  WorldDesc world = room();
  RobotModel model = load_urdf(kSrc + "/models/pioneer3dx/pioneer3dx.urdf");
  RobotConfig config = load_robot_config(kSrc + "/config/pioneer3dx.yaml");
};

// Points of R that one link's top face covers and no other link's above it (the URDF's joints and the
// meshes' extents: the top plate x −0.2575..0.1975, y ±0.1905 at z 0.232; the LMS-200 at (0.018, 0),
// ±0.0775 × ±0.078, top at 0.422; the VC-C4 on the pan/tilt head at (0.018, 0), ±0.055 × ±0.05, on top).
void expect_urdf_colors(const Image& img, const Pose2& X_WR) {
  const auto plate = mtl_kd("top_plate"), laser = mtl_kd("lms200"), camera = mtl_kd("vcc4");
  EXPECT_TRUE(color_is(pixel_of(img, X_WR, {-0.17, 0.12}), plate, "top plate, rear left"));
  EXPECT_TRUE(color_is(pixel_of(img, X_WR, {-0.17, -0.12}), plate, "top plate, rear right"));
  EXPECT_TRUE(color_is(pixel_of(img, X_WR, {0.15, 0.15}), plate, "top plate, front left"));
  EXPECT_TRUE(color_is(pixel_of(img, X_WR, {0.084, 0.0}), laser, "laser, ahead of the camera"));
  EXPECT_TRUE(color_is(pixel_of(img, X_WR, {0.0, 0.064}), laser, "laser, left of the camera"));
  EXPECT_TRUE(color_is(pixel_of(img, X_WR, {0.018, 0.0}), camera, "camera, its centre"));
  EXPECT_TRUE(color_is(pixel_of(img, X_WR, {0.018, -0.03}), camera, "camera, right"));
}

TEST(OverheadSnapshotOf, TheRobotIsDrawnInItsUrdfColoursWhereTheTopViewPutsIt) {
  Rig r;
  const Pose2 start{0.3, -0.2, deg_to_rad(30.0)};
  Simulation sim(r.world, r.model, r.config, start, 1);
  Renderer renderer;
  SimulationScene scene(r.world);
  const Image img = overhead_snapshot_of(sim, scene, renderer, "", kPpm);
  ASSERT_EQ(img.width, 1530);  // 5.1 m × 300
  ASSERT_EQ(img.height, 1230);  // 4.1 m × 300
  expect_urdf_colors(img, start);
  // the top plate is not the floor: the robot is there
  EXPECT_NE(pixel_of(img, start, {-0.17, 0.12}), pixel_of(img, start, {-0.6, 0.0}));

  // driving: the links where the physics has them now
  sim.command_fixed(0.3, 0.4);
  for (int i = 0; i < 20; ++i) sim.step();
  const Pose2 now = sim.pose();
  ASSERT_GT((now.position() - start.position()).norm(), 0.3);
  const Image later = overhead_snapshot_of(sim, scene, renderer, "", kPpm);
  expect_urdf_colors(later, now);
}

TEST(OverheadSnapshotOf, SameRunSameBytes) {
  Rig r;
  std::string png[2];
  for (auto& p : png) {
    Simulation sim(r.world, r.model, r.config, Pose2{0.3, -0.2, 0.5}, 7);
    sim.command_fixed(0.3, 0.4);
    for (int i = 0; i < 15; ++i) sim.step();
    Renderer renderer;
    SimulationScene scene(r.world);
    p = encode_png(overhead_snapshot_of(sim, scene, renderer, "t = 1.5 s"));
  }
  EXPECT_EQ(png[0], png[1]);
}

TEST(OverheadSnapshotOf, DrawsTheRunsGoal) {
  Rig r;
  Simulation sim(r.world, r.model, r.config, Pose2{-1.0, 0.0, 0.0}, 1);
  Renderer renderer;
  SimulationScene scene(r.world);
  const Image without = overhead_snapshot_of(sim, scene, renderer, "", 100.0);
  sim.set_goal(Goal{{1.0, 0.5}, 0.4});
  const Image with = overhead_snapshot_of(sim, scene, renderer, "", 100.0);
  // the rim at the goal's radius east of its centre, in the goal colour; its inside tinted
  const int gx = static_cast<int>(std::floor((1.0 + 0.4 - kXMin) * 100.0)), gy = static_cast<int>(std::floor((kYMax - 0.5) * 100.0));
  const auto rim = with.pixel(gx, gy);
  EXPECT_EQ(rim, (std::array<std::uint8_t, 3>{242, 184, 0}));  // 255 × (0.95, 0.72, 0), rounded
  const int cx = static_cast<int>(std::floor((1.0 - kXMin) * 100.0)), cy = gy;
  EXPECT_NE(with.pixel(cx, cy), without.pixel(cx, cy));
  EXPECT_EQ(with.pixel(cx - 60, cy), without.pixel(cx - 60, cy));  // 0.6 m west: outside the disc
}

TEST(OverheadSnapshotOf, CameraModeInsetsThePtzCamerasLastFrame) {
  Rig r;
  r.config.identification.camera = true;
  const WorldDesc w = load_sdf_world(kSrc + "/worlds/scenario2.sdf");
  // the goal fiducial (id 1) at (6, 0), 3 m ahead, 30° to the left: the camera turns and reads it
  Simulation sim(w, r.model, r.config, Pose2{3.0, 0.0, -0.5235987755982988}, 3);
  sim.command_fixed(0.0, 0.0);
  for (int i = 0; i < 60 && sim.camera_identifier()->frames_rendered() == 0; ++i) sim.step();
  const Image& frame = sim.camera_identifier()->last_frame();
  ASSERT_FALSE(frame.empty());
  Renderer renderer;
  SimulationScene scene(w);
  const Image img = overhead_snapshot_of(sim, scene, renderer, "");
  // top-right corner, 4 px in: the frame's pixels, exactly
  const int x0 = img.width - frame.width - 4, y0 = 4;
  ASSERT_GE(x0, 0);
  int same = 0;
  for (int y = 0; y < frame.height; y += 7)
    for (int x = 0; x < frame.width; x += 7) same += img.pixel(x0 + x, y0 + y) == frame.pixel(x, y);
  const int n = ((frame.height + 6) / 7) * ((frame.width + 6) / 7);
  EXPECT_EQ(same, n);
}

}  // namespace
}  // namespace fuselab
