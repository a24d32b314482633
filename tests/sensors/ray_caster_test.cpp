// PlanarRayCaster against plain btCollisionWorld::rayTest: the same object on every ray of many scans
// in a corridor world and random arenas, and the range error of plain rayTest measured against the
// exact answer (analytic for a wall; the caster elsewhere, itself checked analytically in laser_test).
#include "sensors/ray_caster.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "core/angles.h"
#include "core/rng.h"
#include "support/test_worlds.h"

namespace fuselab {
namespace {

using test::box_geometry;
using test::corridor_room;
using test::cylinder_geometry;
using test::one_body;
using test::pose;
using test::random_arena;
using test::sphere_geometry;
using test::wall_between;

struct Comparison {
  int rays = 0, hits = 0, same_object = 0, grazing = 0;
  std::vector<double> abs_err;  // |Bullet − exact| over rays that hit
};

// Bullet's convex ray cast reports hits up to millimetres outside a box's corner (and misses as
// close inside); a ray that disagrees counts as grazing when the same ray moved sideways by
// kGrazing_m finds Bullet's answer in the exact geometry.
constexpr double kGrazing_m = 0.01;
bool grazing(PlanarRayCaster& caster, const Eigen::Vector3d& o, const Eigen::Vector2d& d, const RayHit& slow) {
  std::vector<RayHit> h;
  for (double side : {-1.0, 1.0})
    for (double k : {0.25, 0.5, 1.0}) {
      const Eigen::Vector3d shifted = o + side * k * kGrazing_m * Eigen::Vector3d(-d.y(), d.x(), 0.0);
      caster.cast(shifted, {d}, 8.0, h);
      if (h[0].object == slow.object && h[0].child == slow.child) return true;
    }
  return false;
}

Comparison compare(World& w, int scans, std::uint64_t seed, double half) {
  PlanarRayCaster caster(w);
  Rng rng(seed);
  Comparison c;
  std::vector<Eigen::Vector2d> dirs(181);
  std::vector<RayHit> fast;
  for (int s = 0; s < scans; ++s) {
    const Eigen::Vector3d o(rng.uniform(-half * 0.9, half * 0.9), rng.uniform(-half * 0.9, half * 0.9), 0.3);
    // skip origins inside an obstacle: Bullet and the caster disagree there on purpose
    const RayHit probe = bullet_ray(w.bullet(), Eigen::Vector3d(o.x(), o.y(), 3.0), o, kRayMask);
    if (probe.hit()) continue;
    // and origins closer than 10 cm to anything (no robot stands there): Bullet's ray cast then
    // misses the surface it starts next to
    {
      std::vector<Eigen::Vector2d> all;
      for (int i = 0; i < 360; ++i) all.emplace_back(std::cos(deg_to_rad(i)), std::sin(deg_to_rad(i)));
      caster.cast(o, all, 8.0, fast);
      bool near = false;
      for (const auto& h : fast) near = near || h.range_m < 0.1;
      if (near) continue;
    }
    const double yaw = rng.uniform(-kPi, kPi);
    for (int i = 0; i < 181; ++i) dirs[i] = {std::cos(yaw + deg_to_rad(i - 90.0)), std::sin(yaw + deg_to_rad(i - 90.0))};
    caster.cast(o, dirs, 8.0, fast);
    for (int i = 0; i < 181; ++i) {
      const Eigen::Vector3d to = o + 8.0 * Eigen::Vector3d(dirs[i].x(), dirs[i].y(), 0.0);
      const RayHit slow = bullet_ray(w.bullet(), o, to, kRayMask);
      ++c.rays;
      if (slow.object == fast[i].object && slow.child == fast[i].child) {
        ++c.same_object;
      } else if (grazing(caster, o, dirs[i], slow)) {
        ++c.grazing;  // within Bullet's tolerance of an outline: either answer is right
      } else {
        ADD_FAILURE() << "ray " << i << " of scan " << s << ": Bullet " << slow.object << " at " << slow.range_m
                      << ", caster " << fast[i].object << " at " << fast[i].range_m << " origin " << o.transpose()
                      << " dir " << dirs[i].transpose() << " bullet shape "
                      << (slow.object ? slow.object->getCollisionShape()->getShapeType() : -1) << " at "
                      << (slow.object ? from_bt(slow.object->getWorldTransform().getOrigin()) : Eigen::Vector3d(0, 0, 0)).transpose();
      }
      if (slow.hit() && slow.object == fast[i].object) {
        ++c.hits;
        c.abs_err.push_back(std::abs(slow.range_m - fast[i].range_m));
      }
    }
  }
  return c;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[static_cast<std::size_t>(q * (v.size() - 1))];
}

void report(const char* what, const Comparison& c) {
  std::cout << what << ": " << c.same_object << "/" << c.rays << " rays hit the same object, " << c.grazing
            << " grazing an outline within " << kGrazing_m * 1000 << " mm; plain rayTest range error"
            << " median " << quantile(c.abs_err, 0.5) * 1000 << " mm, 99% " << quantile(c.abs_err, 0.99) * 1000
            << " mm, max " << quantile(c.abs_err, 1.0) * 1000 << " mm over " << c.hits << " hits\n";
}

TEST(PlanarRayCaster, SameObjectAsRayTestInTheCorridorWorld) {
  World w(corridor_room());
  const Comparison c = compare(w, 60, 11, 7.5);
  report("corridor", c);
  EXPECT_GT(c.rays, 5000);
  EXPECT_EQ(c.same_object + c.grazing, c.rays);
  EXPECT_LT(c.grazing, c.rays / 50);
  EXPECT_GT(c.hits, c.rays / 2);
}

TEST(PlanarRayCaster, SameObjectAsRayTestInRandomArenas) {
  for (int n : {10, 100, 1000}) {
    const WorldDesc d = random_arena(n, 100 + n);
    World w(d);
    const double half = std::max(5.0, std::sqrt(n * 2.0));
    const Comparison c = compare(w, n == 1000 ? 20 : 40, 7 + n, half);
    report(("arena " + std::to_string(n)).c_str(), c);
    EXPECT_EQ(c.same_object + c.grazing, c.rays);
    EXPECT_LT(c.grazing, c.rays / 50);
    EXPECT_GT(c.hits, c.rays / 3);
  }
}

TEST(PlanarRayCaster, PlainRayTestErrorAgainstAnalyticWallAndPost) {
  // a wall 2 m ahead (range 2/cos b) and a 0.3 m post at 3 m: Bullet's convex cast stops short
  WorldDesc d;
  d.models.push_back(wall_between("wall", 2.0 + 0.05, -20, 2.0 + 0.05, 20));
  World w(d);
  WorldDesc d2;
  d2.models.push_back(one_body("post", pose(3.0, 0.0, 0.5, 0.0), cylinder_geometry(0.3, 1.0)));
  World w2(d2);
  double worst_wall = 0, worst_post = 0, worst_fast = 0;
  PlanarRayCaster caster(w);
  std::vector<Eigen::Vector2d> dirs;
  for (int i = -60; i <= 60; ++i) dirs.emplace_back(std::cos(deg_to_rad(i)), std::sin(deg_to_rad(i)));
  std::vector<RayHit> fast;
  const Eigen::Vector3d o(0, 0, 0.3);
  caster.cast(o, dirs, 8.0, fast);
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const double b = std::atan2(dirs[i].y(), dirs[i].x());
    const double exact = 2.0 / std::cos(b);
    const RayHit h = bullet_ray(w.bullet(), o, o + 8.0 * Eigen::Vector3d(dirs[i].x(), dirs[i].y(), 0), kRayMask);
    ASSERT_TRUE(h.hit());
    worst_wall = std::max(worst_wall, std::abs(h.range_m - exact));
    worst_fast = std::max(worst_fast, std::abs(fast[i].range_m - exact));
    // the post: where the ray meets the circle
    const double along = 3.0 * std::cos(b), perp = 3.0 * std::sin(b);
    if (std::abs(perp) < 0.29) {
      const RayHit p = bullet_ray(w2.bullet(), o, o + 8.0 * Eigen::Vector3d(dirs[i].x(), dirs[i].y(), 0), kRayMask);
      ASSERT_TRUE(p.hit());
      worst_post = std::max(worst_post, std::abs(p.range_m - (along - std::sqrt(0.09 - perp * perp))));
    }
  }
  std::cout << "plain rayTest max error: wall " << worst_wall * 1000 << " mm, post " << worst_post * 1000
            << " mm; planar caster: wall " << worst_fast * 1000 << " mm\n";
  ::testing::Test::RecordProperty("bullet_wall_error_mm", std::to_string(worst_wall * 1000));
  ::testing::Test::RecordProperty("bullet_post_error_mm", std::to_string(worst_post * 1000));
  EXPECT_LT(worst_fast, 1e-5);
  // what Bullet's float convex cast gives here; the point is the caster's 1e-5 above
  EXPECT_LT(worst_wall, 0.05);
  EXPECT_LT(worst_post, 0.05);
}

// Exact entry distance of a ray into a box of half sizes h at X_WB (slab method), +inf for a miss.
double ray_box3(const Eigen::Isometry3d& X_WB, const Eigen::Vector3d& h, const Eigen::Vector3d& o_W,
                const Eigen::Vector3d& d_W) {
  const Eigen::Vector3d o = X_WB.inverse() * o_W, d = X_WB.linear().transpose() * d_W;
  double t0 = 0, t1 = 1e9;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (std::abs(o[k]) > h[k]) return INFINITY;
      continue;
    }
    double ta = (-h[k] - o[k]) / d[k], tb = (h[k] - o[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta), t1 = std::min(t1, tb);
  }
  return t0 <= t1 ? t0 : INFINITY;
}

TEST(PlanarRayCaster, TiltedBoxSphereAndTiltedCylinderAgreeWithRayTest) {
  WorldDesc d;
  // a box rolled 30° and pitched 20° (exact polygon slice), a sphere (circle), a cylinder lying down
  // (not sliced: Bullet answers for it), a dynamic box, and a compound of two boxes
  Eigen::Isometry3d X_tilt = pose(3.0, 0.0, 0.4, 0.3);
  X_tilt.linear() = X_tilt.linear() * Eigen::AngleAxisd(deg_to_rad(30), Eigen::Vector3d::UnitX()).toRotationMatrix() *
                    Eigen::AngleAxisd(deg_to_rad(20), Eigen::Vector3d::UnitY()).toRotationMatrix();
  d.models.push_back(one_body("tilted", X_tilt, box_geometry(0.8, 0.6, 0.5)));
  d.models.push_back(one_body("ball", pose(0.0, 3.0, 0.5, 0.0), sphere_geometry(0.5)));
  Eigen::Isometry3d X_log = pose(-3.0, 0.0, 0.25, 0.4);
  X_log.linear() = X_log.linear() * Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  d.models.push_back(one_body("log", X_log, cylinder_geometry(0.25, 2.0)));
  d.models.push_back(one_body("crate", pose(0.0, -3.0, 0.3, 0.7), box_geometry(0.6, 0.6, 0.6), false));
  ModelDesc two = one_body("pair", pose(2.5, 2.5, 0.5, 0.0), box_geometry(0.4, 0.4, 1.0));
  CollisionDesc second = two.links[0].collisions[0];
  second.X_LC.translation() = Eigen::Vector3d(0.5, 0.0, 0.0);
  second.laser_retro = 1.0;
  two.links[0].collisions.push_back(second);
  d.models.push_back(two);
  WorldConfig wc;
  wc.gravity_mps2 = 0.0;
  World w(d, wc);
  PlanarRayCaster caster(w);
  std::vector<Eigen::Vector2d> dirs;
  for (int i = 0; i < 1440; ++i) dirs.emplace_back(std::cos(deg_to_rad(i * 0.25)), std::sin(deg_to_rad(i * 0.25)));
  std::vector<RayHit> fast;
  const Eigen::Vector3d o(0.2, 0.1, 0.3);
  caster.cast(o, dirs, 8.0, fast);
  int hits = 0, bright = 0, graze = 0, exact_box = 0, bullet_false_hits = 0;
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const RayHit slow = bullet_ray(w.bullet(), o, o + 8.0 * Eigen::Vector3d(dirs[i].x(), dirs[i].y(), 0), kRayMask);
    if (fast[i].hit()) {
      EXPECT_NEAR(fast[i].normal_W.norm(), 1.0, 1e-9);
      EXPECT_LT(fast[i].normal_W.head<2>().dot(dirs[i]), 0.0);  // facing the ray
    }
    // the tilted box, exactly: slab test in its own frame
    const double t_box = ray_box3(X_tilt, Eigen::Vector3d(0.4, 0.3, 0.25), o, Eigen::Vector3d(dirs[i].x(), dirs[i].y(), 0));
    if (fast[i].hit() && fast[i].surface().model_index == 0) {
      EXPECT_NEAR(fast[i].range_m, t_box, 1e-5) << "ray " << i;
      ++exact_box;
    }
    if (slow.hit() && slow.surface().model_index == 0 && fast[i].object != slow.object) {
      // Bullet says the box, the caster not: the exact answer must side with the caster
      EXPECT_TRUE(!std::isfinite(t_box) || t_box > fast[i].range_m) << "ray " << i;
      ++bullet_false_hits;
      continue;
    }
    if (slow.object != fast[i].object || slow.child != fast[i].child) {
      ++graze;
      EXPECT_TRUE(grazing(caster, o, dirs[i], slow)) << "ray " << i << " Bullet " << slow.range_m << " model "
                                                     << slow.surface().model_index << " caster " << fast[i].range_m;
      continue;
    }
    if (slow.hit()) {
      ++hits;
      EXPECT_NEAR(slow.range_m, fast[i].range_m, 0.05) << i;
      if (fast[i].surface().laser_retro == 1.0) ++bright;
    }
  }
  EXPECT_LT(graze, 20);
  EXPECT_GT(exact_box, 20);
  std::cout << "tilted box: " << exact_box << " rays exact to 1e-5 m; plain rayTest reported " << bullet_false_hits
            << " hits on it where the exact ray misses it\n";
  EXPECT_GT(hits, 200);
  EXPECT_GT(bright, 5);
  EXPECT_GT(caster.stats().fallback_tests, 0u);  // the lying cylinder went to Bullet
}

TEST(PlanarRayCaster, StaticSliceIsCachedAndRebuiltWhenThePlaneLeavesItsBand) {
  World w(corridor_room());
  PlanarRayCaster caster(w);
  std::vector<Eigen::Vector2d> dirs{{1, 0}, {0, 1}};
  std::vector<RayHit> out;
  caster.cast({0, 0, 0.3}, dirs, 8.0, out);
  caster.cast({0.5, 0, 0.30001}, dirs, 8.0, out);  // same band: walls stand 0..1 m
  EXPECT_EQ(caster.stats().static_slices, 1u);
  caster.cast({0.5, 0, 1.5}, dirs, 8.0, out);  // above every wall: nothing to see
  EXPECT_EQ(caster.stats().static_slices, 2u);
  EXPECT_FALSE(out[0].hit());
  EXPECT_EQ(out[0].range_m, 8.0);
  w.bump_structure_version();
  caster.cast({0.5, 0, 1.5}, dirs, 8.0, out);
  EXPECT_EQ(caster.stats().static_slices, 3u);
}

}  // namespace
}  // namespace fuselab

namespace fuselab {
namespace {

TEST(PlanarRayCaster, StaticTriangleMeshIsSlicedExactly) {
  // a 1 m cube as an OBJ triangle mesh (static: a BVH triangle mesh in Bullet), its near face at x = 2.5
  const std::string path = ::testing::TempDir() + "/fuselab_sensors_cube.obj";
  {
    FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs(
        "v -0.5 -0.5 -0.5\nv 0.5 -0.5 -0.5\nv 0.5 0.5 -0.5\nv -0.5 0.5 -0.5\n"
        "v -0.5 -0.5 0.5\nv 0.5 -0.5 0.5\nv 0.5 0.5 0.5\nv -0.5 0.5 0.5\n"
        "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n",
        f);
    std::fclose(f);
  }
  Geometry g;
  g.type = GeometryType::kMesh;
  g.mesh_path = path;
  WorldDesc d;
  d.models.push_back(one_body("cube", pose(3.0, 0.0, 0.5, 0.0), g));
  World w(d);
  PlanarRayCaster caster(w);
  std::vector<Eigen::Vector2d> dirs;
  for (int i = -20; i <= 20; ++i) dirs.emplace_back(std::cos(deg_to_rad(i * 0.5)), std::sin(deg_to_rad(i * 0.5)));
  std::vector<RayHit> fast;
  const Eigen::Vector3d o(0, 0, 0.3);
  caster.cast(o, dirs, 8.0, fast);
  int hits = 0;
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const double b = std::atan2(dirs[i].y(), dirs[i].x());
    const double y = 2.5 * std::tan(b);
    if (std::abs(std::abs(y) - 0.5) < 1e-3) continue;
    const RayHit slow = bullet_ray(w.bullet(), o, o + 8.0 * Eigen::Vector3d(dirs[i].x(), dirs[i].y(), 0), kRayMask);
    EXPECT_EQ(slow.object, fast[i].object) << i;
    if (std::abs(y) < 0.5) {
      ASSERT_TRUE(fast[i].hit()) << i;
      EXPECT_NEAR(fast[i].range_m, 2.5 / std::cos(b), 1e-5) << i;
      EXPECT_NEAR(fast[i].normal_W.x(), -1.0, 1e-9);
      ++hits;
    } else {
      EXPECT_FALSE(fast[i].hit()) << i;
    }
  }
  EXPECT_GT(hits, 20);
  EXPECT_GT(caster.stats().static_primitives, 3u);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace fuselab

namespace fuselab {
namespace {

// cast_fan against cast, bit for bit: the range, object, child and normal of every ray. The fans are
// built as the laser builds them (each bearing's direction rotated by the yaw), over 180° at 1°, 0.5°
// and 0.25°, and over 358° at 1°, at yaws around the circle (the ±π wrap inside the fan included);
// origins anywhere, inside obstacles too, where the rays meet the inside of a box or a circle.
struct FanCase {
  int samples;
  double fov_rad;
};

int compare_fan_with_cast(World& w, std::uint64_t seed, double half, int scans, bool expect_fan_pass) {
  PlanarRayCaster fan_caster(w), ray_caster(w);
  Rng rng(seed);
  std::vector<RayHit> by_fan, by_rays;
  int hits = 0;
  for (const FanCase fc : {FanCase{181, kPi}, FanCase{361, kPi}, FanCase{721, kPi}, FanCase{359, deg_to_rad(358)}}) {
    const std::size_t n = static_cast<std::size_t>(fc.samples);
    std::vector<double> cb(n), sb(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double b = -fc.fov_rad / 2 + fc.fov_rad * static_cast<double>(i) / static_cast<double>(n - 1);
      cb[i] = std::cos(b), sb[i] = std::sin(b);
    }
    std::vector<Eigen::Vector2d> dirs(n);
    for (int s = 0; s < scans; ++s) {
      const Eigen::Vector3d o(rng.uniform(-half, half), rng.uniform(-half, half), 0.3);
      const double yaw = rng.uniform(-kPi, kPi);
      const double c = std::cos(yaw), sn = std::sin(yaw);
      for (std::size_t i = 0; i < n; ++i) dirs[i] = {c * cb[i] - sn * sb[i], sn * cb[i] + c * sb[i]};
      fan_caster.cast_fan(o, yaw - fc.fov_rad / 2, fc.fov_rad / static_cast<double>(n - 1), dirs, 8.0, by_fan);
      ray_caster.cast(o, dirs, 8.0, by_rays);
      for (std::size_t i = 0; i < n; ++i) {
        const RayHit& a = by_fan[i];
        const RayHit& b = by_rays[i];
        EXPECT_EQ(a.range_m, b.range_m) << "scan " << s << " ray " << i << " of " << n;
        EXPECT_EQ(a.object, b.object) << "scan " << s << " ray " << i << " of " << n;
        EXPECT_EQ(a.child, b.child) << "scan " << s << " ray " << i << " of " << n;
        EXPECT_TRUE(a.normal_W == b.normal_W) << "scan " << s << " ray " << i << " of " << n;
        if (a.hit()) ++hits;
      }
    }
  }
  if (expect_fan_pass) EXPECT_EQ(fan_caster.stats().fan_casts, 4u * scans);
  else EXPECT_EQ(fan_caster.stats().fan_casts, 0u);
  EXPECT_EQ(fan_caster.stats().rays, ray_caster.stats().rays);
  return hits;
}

TEST(PlanarRayCasterFan, SameHitsAsTheGridWalkInTheCorridorWorld) {
  World w(corridor_room());
  EXPECT_GT(compare_fan_with_cast(w, 11, 8.5, 60, true), 20000);
}

TEST(PlanarRayCasterFan, SameHitsAsTheGridWalkInRandomArenasOfBoxesAndCylinders) {
  for (int n : {10, 100}) {
    World w(random_arena(n, 300 + n, 0.0, 0.0));
    const double half = std::max(5.0, std::sqrt(n * 2.0));
    EXPECT_GT(compare_fan_with_cast(w, 20 + n, half, 40, true), 10000) << n << " obstacles";
  }
}

TEST(PlanarRayCasterFan, SameHitsWithADynamicBodyAndFromOnAWallsLine) {
  WorldDesc d = corridor_room();
  d.models.push_back(one_body("crate", pose(1.0, 1.0, 0.3, 0.4), box_geometry(0.6, 0.6, 0.6), false));
  d.models.push_back(one_body("ball", pose(-1.0, 2.0, 0.3, 0.0), sphere_geometry(0.3), false));
  WorldConfig wc;
  wc.gravity_mps2 = 0.0;
  World w(d, wc);
  EXPECT_GT(compare_fan_with_cast(w, 7, 4.0, 40, true), 10000);
  // an origin on the line of the north wall's inner face (y = 5.95), looking along it
  PlanarRayCaster a(w), b(w);
  std::vector<Eigen::Vector2d> dirs;
  for (int i = 0; i < 181; ++i) dirs.emplace_back(std::cos(deg_to_rad(i - 90.0)), std::sin(deg_to_rad(i - 90.0)));
  std::vector<RayHit> ha, hb;
  a.cast_fan({2.0, 5.95, 0.3}, -kPi / 2, kPi / 180, dirs, 8.0, ha);
  b.cast({2.0, 5.95, 0.3}, dirs, 8.0, hb);
  EXPECT_EQ(a.stats().fan_casts, 1u);
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    EXPECT_EQ(ha[i].range_m, hb[i].range_m) << i;
    EXPECT_EQ(ha[i].object, hb[i].object) << i;
  }
}

TEST(PlanarRayCasterFan, AHitAtExactlyOneRangeGoesToThePrimitiveFirstInTheSlice) {
  // Two boxes whose west faces lie on one line x = x0: a long one (y −2…2, nearest point 1 m away)
  // and a short one (y 0.5…1, nearest 1.118 m). Both faces give a ray the same t = x0 / dx, bit for
  // bit (their edges are powers of two long). The fan tests the nearer first; the hit must still go to
  // whichever comes first in the world, as in slice order.
  const auto scan = [](bool short_first) {
    WorldDesc d;
    const ModelDesc long_box = one_body("long", pose(1.05, 0.0, 0.3), box_geometry(0.1, 4.0, 0.6));
    const ModelDesc short_box = one_body("short", pose(1.05, 0.75, 0.3), box_geometry(0.1, 0.5, 0.6));
    d.models = short_first ? std::vector<ModelDesc>{short_box, long_box} : std::vector<ModelDesc>{long_box, short_box};
    World w(d);
    PlanarRayCaster caster(w);
    std::vector<Eigen::Vector2d> dirs;
    for (int i = 0; i < 181; ++i) dirs.emplace_back(std::cos(deg_to_rad(i - 90.0)), std::sin(deg_to_rad(i - 90.0)));
    std::vector<RayHit> hits;
    caster.cast_fan({0.0, 0.0, 0.3}, -kPi / 2, kPi / 180, dirs, 8.0, hits);
    EXPECT_EQ(caster.stats().fan_casts, 1u);
    const btCollisionObject* short_object = w.bodies()[short_first ? 0 : 1].object;
    int on_short = 0, ties = 0;
    for (int i = 0; i < 181; ++i) {
      const double y = std::tan(deg_to_rad(i - 90.0));  // where the ray meets x = 1
      if (y > 0.51 && y < 0.99) {
        ++ties;
        on_short += hits[static_cast<std::size_t>(i)].object == short_object ? 1 : 0;
      }
    }
    EXPECT_EQ(ties, 17);  // 28° … 44°
    return on_short;
  };
  EXPECT_EQ(scan(true), 17);  // the short face first in the world: every tie is its
  EXPECT_EQ(scan(false), 0);  // second: none
}

TEST(PlanarRayCasterFan, ShapesBulletAnswersForSendTheFanToTheGridWalk) {
  // a cylinder lying down is not sliced: Bullet answers for it, so the fan takes the walk
  WorldDesc d = corridor_room();
  Eigen::Isometry3d X_log = pose(-1.0, 2.0, 0.25, 0.4);
  X_log.linear() = X_log.linear() * Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  d.models.push_back(one_body("log", X_log, cylinder_geometry(0.25, 2.0)));
  World w(d);
  compare_fan_with_cast(w, 5, 4.0, 5, false);
}

}  // namespace
}  // namespace fuselab
