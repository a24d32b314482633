// World (Bullet) built from world descriptions: bodies, surfaces, free fall and rest, and the
// generated corridors measured by ray casts.
#include "world/world.h"

#include <gtest/gtest.h>

#include <cmath>

#include "world/generators.h"
#include "world/sdf_loader.h"

namespace fuselab {
namespace {

constexpr double kG = 9.81;
constexpr double kDt = 1.0 / 240.0;
/// Accuracy of btCollisionWorld::rayTest against btCylinderShapeZ (sub-simplex convex cast):
/// errors of -7.7 .. 0 mm measured on a r = 0.1 m cylinder at 1..11 m (unit: m).
constexpr double kCylinderRayTol_m = 0.01;

WorldDesc ball_world(double radius_m, double z0_m) {
  return parse_sdf_world(R"(<?xml version="1.0"?>
<sdf version="1.9">
  <world name="drop">
    <model name="ground_plane">
      <static>true</static>
      <link name="link"><collision name="c"><geometry><plane><normal>0 0 1</normal></plane></geometry></collision></link>
    </model>
    <model name="ball">
      <pose>0 0 )" + std::to_string(z0_m) + R"( 0 0 0</pose>
      <link name="link">
        <inertial><mass>1</mass><inertia><ixx>0.004</ixx><iyy>0.004</iyy><izz>0.004</izz></inertia></inertial>
        <collision name="c"><geometry><sphere><radius>)" + std::to_string(radius_m) + R"(</radius></sphere></geometry></collision>
      </link>
    </model>
  </world>
</sdf>
)",
                         "drop.sdf");
}

TEST(World, BuildsOneBodyPerLinkWithCollisions) {
  const WorldDesc d = ball_world(0.1, 1.0);
  World w(d);
  ASSERT_EQ(w.bodies().size(), 2u);
  EXPECT_TRUE(w.bodies()[0].is_static);
  EXPECT_EQ(w.bodies()[0].rigid, nullptr);
  EXPECT_FALSE(w.bodies()[1].is_static);
  ASSERT_NE(w.bodies()[1].rigid, nullptr);
  EXPECT_FLOAT_EQ(1.0f / w.bodies()[1].rigid->getInvMass(), 1.0f);
  // The world had its own ground: no extra plane added.
  EXPECT_EQ(w.bullet().getNumCollisionObjects(), 2);
}

TEST(World, DroppedSphereFallsFreelyThenRestsOnTheGround) {
  const double r = 0.1, z0 = 1.0;
  World w(ball_world(r, z0));
  btRigidBody* ball = w.bodies().at(1).rigid;
  ASSERT_NE(ball, nullptr);
  // Free fall under Bullet's semi-implicit Euler: after n steps v = -g n dt, z = z0 - g dt² n(n+1)/2.
  // Contact starts when z reaches r, at t = sqrt(2 (z0 - r) / g) = 0.428 s; step to 0.4 s.
  const int n = 96;
  for (int i = 0; i < n; ++i) w.step(kDt);
  EXPECT_NEAR(w.time_s(), n * kDt, 1e-12);
  const double z_fall = z0 - kG * kDt * kDt * n * (n + 1) / 2;
  EXPECT_NEAR(ball->getCenterOfMassPosition().z(), z_fall, 1e-5);  // float precision
  EXPECT_NEAR(ball->getLinearVelocity().z(), -kG * n * kDt, 1e-4);
  // Then it lands and rests near z = r (Bullet lets contacts sink by a fraction of its margin).
  for (int i = 0; i < 2 * 240; ++i) w.step(kDt);
  EXPECT_NEAR(ball->getCenterOfMassPosition().z(), r, 0.005);
  EXPECT_NEAR(ball->getLinearVelocity().length(), 0.0, 0.01);
  EXPECT_NEAR(ball->getCenterOfMassPosition().x(), 0.0, 1e-6);
  EXPECT_NEAR(ball->getCenterOfMassPosition().y(), 0.0, 1e-6);
}

/// Distance along a ray to the first thing sensors see (kRayMask), or -1.
double ray(const World& w, Eigen::Vector3d from, Eigen::Vector3d to, SurfaceInfo* hit_surface = nullptr) {
  btCollisionWorld::ClosestRayResultCallback cb(to_bt(from), to_bt(to));
  cb.m_collisionFilterGroup = kGroupRobot;
  cb.m_collisionFilterMask = kRayMask;
  w.bullet().rayTest(to_bt(from), to_bt(to), cb);
  if (!cb.hasHit()) return -1;
  if (hit_surface) *hit_surface = World::surface(cb.m_collisionObject, 0);
  return cb.m_closestHitFraction * (to - from).norm();
}

TEST(World, GeneratedCorridorsMeasureTheirWidthsByRayCast) {
  CorridorsLayout L;
  const WorldDesc d = parse_sdf_world(generate_corridors(CorridorsOptions{}, &L), "corridors.sdf");
  World w(d);
  for (const auto& c : L.corridors) {
    SCOPED_TRACE(c.width_m);
    const Eigen::Vector3d mid((c.x_begin_m + c.x_end_m) / 2, c.y_m, 0.2);
    // From the centre line, the walls are half the clear width away on either side.
    EXPECT_NEAR(ray(w, mid, mid + Eigen::Vector3d(0, 5, 0)), c.width_m / 2, 1e-5);
    EXPECT_NEAR(ray(w, mid, mid + Eigen::Vector3d(0, -5, 0)), c.width_m / 2, 1e-5);
  }
  // Along the middle corridor's axis from the start area, the first hit is the goal fiducial's
  // near surface (x = 7 - 0.1), bright, with its id; along the others the east wall (x = 9).
  // Box hits are exact to float precision; Bullet's convex ray cast against a cylinder is not
  // (measured: up to 7.7 mm short with the default sub-simplex cast), hence kCylinderRayTol.
  const Eigen::Vector3d start(-1, L.corridors[1].y_m, 0.2);
  SurfaceInfo s;
  EXPECT_NEAR(ray(w, start, start + Eigen::Vector3d(20, 0, 0), &s), 7.9, kCylinderRayTol_m);
  EXPECT_EQ(s.fiducial_id, 1);
  EXPECT_EQ(s.laser_retro, 1.0);
  const Eigen::Vector3d south(-1, L.corridors[0].y_m, 0.2);
  EXPECT_NEAR(ray(w, south, south + Eigen::Vector3d(20, 0, 0), &s), 10.0, 1e-5);
  EXPECT_EQ(s.fiducial_id, -1);
  EXPECT_EQ(s.laser_retro, 0.0);
  // Rays never see the floor.
  EXPECT_EQ(ray(w, Eigen::Vector3d(-2, 0, 0.2), Eigen::Vector3d(-2, 0, -1)), -1);
}

TEST(World, GapAndBypassByRayCast) {
  GapLayout L;
  World w(parse_sdf_world(generate_gap(GapOptions{}, &L), "gap.sdf"));
  // Through the gap on the axis to the fiducial at x = 6 (near face 5.9).
  EXPECT_NEAR(ray(w, Eigen::Vector3d(-2, 0, 0.2), Eigen::Vector3d(10, 0, 0.2)), 7.9, kCylinderRayTol_m);
  // Across the bypass: from the block's north face up to the north wall, 3 m.
  const Eigen::Vector3d b(1, L.bypass.y_min_m + 1e-3, 0.2);
  EXPECT_NEAR(ray(w, b, b + Eigen::Vector3d(0, 10, 0)), 3.0 - 1e-3, 1e-5);
  // Along the bypass centre from the west waypoint: clear past the block to the east wall (x = 8).
  const Vec2 p = L.bypass_waypoints[0];
  EXPECT_NEAR(ray(w, Eigen::Vector3d(p.x, p.y, 0.2), Eigen::Vector3d(20, p.y, 0.2)), 9.0, 1e-5);
}

TEST(World, ArenaObstaclesAreOneCompoundThatRaysHit) {
  ArenaOptions o;
  o.obstacles = 50;
  ArenaLayout L;
  World w(parse_sdf_world(generate_arena(o, &L), "arena.sdf"));
  ASSERT_EQ(w.bodies().size(), 6u);  // ground, 4 walls, obstacles
  // A vertical ray down onto each obstacle's centre hits its top face (z = 0.5) and names the model.
  for (const auto& ob : L.obstacles) {
    const Eigen::Vector3d top(ob.xy.x, ob.xy.y, 2.0);
    SurfaceInfo s;
    EXPECT_NEAR(ray(w, top, Eigen::Vector3d(ob.xy.x, ob.xy.y, -1.0), &s), 1.5, ob.is_box ? 1e-5 : kCylinderRayTol_m);
    EXPECT_EQ(s.model_index, 5);
  }
}

}  // namespace
}  // namespace fuselab
