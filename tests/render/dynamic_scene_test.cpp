// Camera frames see the world as it is now: a dynamic box pushed through the physics is drawn where the
// physics put it in the next frame (update_dynamic_bodies), a static one stays where it was described.
#include <gtest/gtest.h>

#include <cmath>

#include "core/angles.h"
#include "render/renderer.h"
#include "render/scene.h"
#include "support/test_worlds.h"
#include "world/world.h"

namespace fuselab {
namespace {

const Rgba kRed{1.0f, 0.0f, 0.0f, 1.0f};

// Mean column of the pixels where red clearly dominates, and their count.
std::pair<double, int> red_column(const Image& img) {
  double sx = 0;
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const auto p = img.pixel(x, y);
      if (p[0] > 60 && p[1] < p[0] / 4 && p[2] < p[0] / 4) {
        sx += x + 0.5;
        ++n;
      }
    }
  return {n ? sx / n : -1.0, n};
}

// A 0.4 m box of 1 kg resting on a static floor 4 m ahead of the camera; the camera 1 m up at the
// origin, looking along +x with a 60° field of view, 320 × 240.
struct Rig {
  WorldDesc desc = [] {
    WorldDesc d;
    d.models.push_back(test::one_body("floor", test::pose(0, 0, -0.5), test::box_geometry(40, 40, 1.0)));
    d.models.push_back(test::one_body("box", test::pose(4, 0, 0.2), test::box_geometry(0.4, 0.4, 0.4), false));
    return d;
  }();
  World world{desc};
  std::vector<SceneItem> scene = scene_from_world(desc);
  CameraView view = [] {
    Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
    X_WC.translation() << 0, 0, 1.0;
    return CameraView::perspective(X_WC, deg_to_rad(60.0), 320, 240);
  }();
  Rig() {
    for (auto& it : scene)
      if (it.model_index == 1) it.color = kRed;
  }
  btRigidBody* box() const {
    for (const auto& b : world.bodies())
      if (b.model_index == 1) return b.rigid;
    return nullptr;
  }
};

TEST(DynamicScene, APushedBoxIsDrawnWhereThePhysicsPutItInTheNextFrame) {
  Rig r;
  Renderer renderer;
  ASSERT_NE(r.box(), nullptr);
  const auto [cx0, n0] = red_column(renderer.render(r.scene, r.view));
  ASSERT_GT(n0, 100);
  EXPECT_NEAR(cx0, 160.0, 1.5);  // straight ahead

  // push it to the left (+y) and let the physics carry it for 0.5 s
  r.box()->activate(true);
  r.box()->setLinearVelocity(btVector3(0, 3.0, 0));
  for (int k = 0; k < 25; ++k) r.world.step(0.02);
  const Eigen::Vector3d p = from_bt(r.box()->getWorldTransform().getOrigin());
  ASSERT_GT(p.y(), 0.3) << "the push moved it";

  // before the update the frame still shows it straight ahead; after it, where the body is
  EXPECT_NEAR(red_column(renderer.render(r.scene, r.view)).first, cx0, 0.5);
  update_dynamic_bodies(r.scene, r.world);
  for (const auto& it : r.scene) {
    if (it.model_index == 1) {
      EXPECT_LT((it.X_WG.translation() - p).norm(), 1e-6);
    }
  }
  const auto [cx1, n1] = red_column(renderer.render(r.scene, r.view));
  ASSERT_GT(n1, 100);
  // pinhole: a point at lateral offset y and depth x is f·y/x left of the centre, f = 160 / tan 30°;
  // the box's visible front face is 0.2 m nearer than its centre
  const double f = 160.0 / std::tan(deg_to_rad(30.0));
  EXPECT_NEAR(cx1, 160.0 - f * p.y() / (p.x() - 0.2), 4.0);
  EXPECT_LT(cx1, cx0 - 10.0);

  // the floor, static, never moves
  for (const auto& it : r.scene) {
    if (it.model_index == 0) {
      EXPECT_NEAR(it.X_WG.translation().z(), -0.5, 1e-12);
    }
  }
}

}  // namespace
}  // namespace fuselab
