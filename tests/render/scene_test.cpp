#include "render/scene.h"

#include <gtest/gtest.h>

namespace fuselab {
namespace {

WorldDesc two_models() {
  WorldDesc w;
  ModelDesc wall;
  wall.name = "wall";
  wall.X_WM = Eigen::Translation3d(1, 2, 0) * Eigen::Isometry3d::Identity();
  LinkDesc wl;
  CollisionDesc wc;  // no visual: drawn from its collision
  wc.geometry.box_size = {4, 0.2, 1};
  wc.X_LC = Eigen::Translation3d(0, 0, 0.5) * Eigen::Isometry3d::Identity();
  wl.collisions.push_back(wc);
  wall.links.push_back(wl);
  w.models.push_back(wall);

  ModelDesc beacon;
  beacon.name = "goal";
  beacon.is_static = false;
  beacon.fiducial_id = 27;
  beacon.X_WM = Eigen::Translation3d(5, 0, 0) * Eigen::Isometry3d::Identity();
  LinkDesc bl;
  VisualDesc base;  // a sphere first: not bandable
  base.geometry.type = GeometryType::kSphere;
  base.geometry.radius = 0.05;
  VisualDesc body;
  body.geometry.type = GeometryType::kCylinder;
  body.geometry.radius = 0.1;
  body.geometry.length = 0.45;
  body.X_LV = Eigen::Translation3d(0, 0, 0.3) * Eigen::Isometry3d::Identity();
  bl.visuals = {base, body};
  beacon.links.push_back(bl);
  w.models.push_back(beacon);
  return w;
}

TEST(Scene, ModelsAtTheirDescribedPosesAndTheFiducialOnItsCylinder) {
  const WorldDesc w = two_models();
  const auto s = scene_from_world(w);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_TRUE(s[0].X_WG.translation().isApprox(Eigen::Vector3d(1, 2, 0.5)));
  EXPECT_EQ(s[0].fiducial_id, -1);
  EXPECT_EQ(s[0].model_index, 0);
  EXPECT_EQ(s[1].geometry.type, GeometryType::kSphere);
  EXPECT_EQ(s[1].fiducial_id, -1);
  EXPECT_EQ(s[2].fiducial_id, 27);
  EXPECT_TRUE(s[2].X_WG.translation().isApprox(Eigen::Vector3d(5, 0, 0.3)));
}

TEST(Scene, UpdateLinkPoseMovesOnlyThatLinksItems) {
  const WorldDesc w = two_models();
  auto s = scene_from_world(w);
  const Eigen::Isometry3d X_WL = Eigen::Translation3d(7, 1, 0) * Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ());
  update_link_pose(s, w, 1, 0, X_WL);
  EXPECT_TRUE(s[0].X_WG.translation().isApprox(Eigen::Vector3d(1, 2, 0.5)));
  EXPECT_TRUE(s[1].X_WG.translation().isApprox(Eigen::Vector3d(7, 1, 0)));
  EXPECT_TRUE(s[2].X_WG.translation().isApprox(Eigen::Vector3d(7, 1, 0.3)));
  EXPECT_TRUE(s[2].X_WG.linear().isApprox(X_WL.linear()));
}

}  // namespace
}  // namespace fuselab
