// The teach messages' pure parts: base64, colours, weights, the geometry of a world built here.
#include "web/messages.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "robot/robot_model.h"

namespace fuselab::web {
namespace {

TEST(Base64, Rfc4648TestVectors) {
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foo"), "Zm9v");
  EXPECT_EQ(base64("foob"), "Zm9vYg==");
  EXPECT_EQ(base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(base64(std::string("\xff\x00\x80", 3)), "/wCA");
}

TEST(Colors, HexOfTheSnapshotsColours) {
  EXPECT_EQ(hex_color(Rgba{1, 0, 0.5f, 1}), "#ff0080");
  EXPECT_EQ(hex_color(Rgba{0.85f, 0.1f, 0.1f, 1}), "#d91a1a");  // overlay_color(0): 0.85·255 = 216.75
  const nlohmann::json c = behavior_colors({"avoid", "wander"});
  EXPECT_EQ(c["avoid"], "#d91a1a");
  EXPECT_EQ(c["wander"], "#1a991a");  // overlay_color(1): {0.1, 0.6, 0.1}
  EXPECT_EQ(c["fused"], "#000000");
}

TEST(Weights, NonFiniteIsNull) {
  const nlohmann::json w = weights_json({"avoid", "wander"}, {1.0, std::nan("")});
  EXPECT_EQ(w["avoid"], 1.0);
  EXPECT_TRUE(w["wander"].is_null());
}

TEST(Geometry, ABoxWallAndACylinderAsPolygonsInTheWorldFrame) {
  WorldDesc w;
  ModelDesc wall;
  wall.name = "wall";
  wall.X_WM = Eigen::Translation3d(2.0, 1.0, 0.5) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
  LinkDesc l;
  CollisionDesc box;
  box.geometry.type = GeometryType::kBox;
  box.geometry.box_size = {4.0, 0.2, 1.0};
  l.collisions.push_back(box);
  wall.links.push_back(l);
  w.models.push_back(wall);
  ModelDesc post;
  post.name = "post";
  post.X_WM = Eigen::Translation3d(-1.0, 0.0, 0.5) * Eigen::Isometry3d::Identity();
  LinkDesc pl;
  CollisionDesc cyl;
  cyl.geometry.type = GeometryType::kCylinder;
  cyl.geometry.radius = 0.5;
  cyl.geometry.length = 1.0;
  pl.collisions.push_back(cyl);
  post.links.push_back(pl);
  w.models.push_back(post);
  RobotModel robot;
  RobotConfig rc;
  const nlohmann::json g = geometry_message(w, robot, rc, Pose2{0.5, -0.5, 0.25}, Goal{{3.0, 4.0}, 0.4});
  ASSERT_EQ(g["walls"].size(), 2u);
  // the 4 m × 0.2 m box turned by 90° about (2, 1): x in [1.9, 2.1], y in [-1, 3]
  double xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
  for (const auto& p : g["walls"][0]) {
    xmin = std::min(xmin, p[0].get<double>());
    xmax = std::max(xmax, p[0].get<double>());
    ymin = std::min(ymin, p[1].get<double>());
    ymax = std::max(ymax, p[1].get<double>());
  }
  EXPECT_NEAR(xmin, 1.9, 1e-12);
  EXPECT_NEAR(xmax, 2.1, 1e-12);
  EXPECT_NEAR(ymin, -1.0, 1e-12);
  EXPECT_NEAR(ymax, 3.0, 1e-12);
  ASSERT_EQ(g["walls"][1].size(), 24u);  // the cylinder as a 24-gon of radius 0.5 about (-1, 0)
  for (const auto& p : g["walls"][1]) EXPECT_NEAR(std::hypot(p[0].get<double>() + 1.0, p[1].get<double>()), 0.5, 1e-12);
  // bounds: the models' box (the cylinder reaches x = -1.5, the wall y = 3)
  EXPECT_NEAR(g["bounds"][0].get<double>(), -1.5, 1e-9);
  EXPECT_NEAR(g["bounds"][3].get<double>(), 3.0, 1e-9);
  EXPECT_EQ(g["goal"]["x"], 3.0);
  EXPECT_EQ(g["goal"]["radius_m"], 0.4);
  EXPECT_EQ(g["start"]["yaw_rad"], 0.25);
  EXPECT_EQ(g["laser"]["angles_rad"].size(), static_cast<std::size_t>(rc.sensors.laser.samples));
  EXPECT_NEAR(g["laser"]["angles_rad"].back().get<double>(), rc.sensors.laser.fov_rad / 2, 1e-12);
}

// A mesh's diffuse colour (its .mtl's Kd) times the visual's own, as the renderer draws it: a mesh
// written here with Kd 0.5 0.25 1.0 under a visual of colour (0.8, 1, 1) is #6640ff
// (0.4·255 = 102, 0.25·255 = 63.75, 255); a link whose visual is a box keeps the visual's colour.
TEST(Geometry, RobotColoursAreTheMeshesDiffuseColoursTimesTheVisuals) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("fuselab-colours-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "part.mtl") << "newmtl part\nKd 0.5 0.25 1.0\n";
  std::ofstream(dir / "part.obj") << "mtllib part.mtl\nusemtl part\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  RobotModel robot;
  RobotLink meshed;
  meshed.name = "shell";
  VisualDesc v;
  v.geometry.type = GeometryType::kMesh;
  v.geometry.mesh_path = (dir / "part.obj").string();
  v.color = {0.8f, 1.0f, 1.0f, 1.0f};
  meshed.visuals.push_back(v);
  RobotLink boxed;
  boxed.name = "block";
  VisualDesc b;
  b.geometry.type = GeometryType::kBox;
  b.color = {0.2f, 0.4f, 0.6f, 1.0f};
  boxed.visuals.push_back(b);
  robot.links = {meshed, boxed};
  robot.root = 0;
  const nlohmann::json g = geometry_message(WorldDesc{}, robot, RobotConfig{}, Pose2{}, std::nullopt);
  std::filesystem::remove_all(dir);
  EXPECT_EQ(g["robot_colors"]["shell"], "#6640ff");
  EXPECT_EQ(g["robot_colors"]["body"], "#6640ff");  // the root link's
  EXPECT_EQ(g["robot_colors"]["block"], "#336699");
}

// The shipped Pioneer: its chassis is drawn in chassis.mtl's Kd (0.72 0.08 0.06: #b8140f) and its
// laser in lms200.mtl's (0.2 0.3 0.75: #334dbf), the colours the overhead snapshots show.
TEST(Geometry, TheShippedPioneersColoursAreItsMeshMaterials) {
  const std::string src = FUSELAB_SOURCE_DIR;
  const RobotModel robot = load_urdf(src + "/models/pioneer3dx/pioneer3dx.urdf", {src + "/models"});
  const nlohmann::json g = geometry_message(WorldDesc{}, robot, RobotConfig{}, Pose2{}, std::nullopt);
  EXPECT_EQ(g["robot_colors"]["chassis"], "#b8140f");
  EXPECT_EQ(g["robot_colors"]["laser"], "#334dbf");
}

}  // namespace
}  // namespace fuselab::web
