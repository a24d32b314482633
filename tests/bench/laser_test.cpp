// The laser figure: the mount it scans from, the planar caster's agreement with plain rayTest in
// scenario 1, and the section's keys. Rays per second are only checked to be figures.
#include "bench/laser.h"

#include <gtest/gtest.h>

#include "bench_test_inputs.h"

#include <cmath>
#include <set>
#include <string>

#include "core/pose2_isometry.h"

namespace fuselab::bench {
namespace {

using testing_inputs::Inputs;
using testing_inputs::inputs;

TEST(LaserMount, IsTheUrdfsLaserJoint) {
  // models/pioneer3dx: laser_joint at xyz 0.018 0 0.3 from base_link, not rotated (docs/architecture.md)
  const Eigen::Isometry3d X_RL = laser_mount(inputs().in());
  EXPECT_NEAR(X_RL.translation().x(), 0.018, 1e-4);
  EXPECT_NEAR(X_RL.translation().y(), 0.0, 1e-4);
  EXPECT_NEAR(X_RL.translation().z(), 0.3, 1e-4);
  EXPECT_TRUE(X_RL.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-5));
}

TEST(CompareLaser, ThePlanarCasterAgreesWithRayTestInTheCorridors) {
  const Eigen::Isometry3d X_RL = laser_mount(inputs().in());
  std::vector<Eigen::Isometry3d> X_WL;
  for (double x : {0.5, 1.5, 2.5}) X_WL.push_back(isometry(Pose2{x, -3.0, 0.0}) * X_RL);
  const LaserFigures f = compare_laser(inputs().world, inputs().robot.config, X_WL, 181, 2);
  EXPECT_TRUE(std::isfinite(f.planar_rays_per_s));
  EXPECT_GT(f.planar_rays_per_s, 0.0);
  EXPECT_TRUE(std::isfinite(f.bullet_rays_per_s));
  EXPECT_GT(f.bullet_rays_per_s, 0.0);
  EXPECT_GE(f.agree_1cm, f.agree_1mm);
  EXPECT_LE(f.agree_1cm, 1.0);
  EXPECT_GT(f.agree_1mm, 0.95);  // the same walls by two methods
  EXPECT_LT(f.hit_miss_mismatch, 0.05);
  EXPECT_GE(f.max_diff_m, 0.0);
  EXPECT_EQ(f.scans_tilted_fraction, 0.0);
}

TEST(MeasureLaser, ScansFromTheRunsPosesAndHasItsKeys) {
  RunFigures run;
  run.poses = {Pose2{0.5, -3.0, 0.0}, Pose2{0.7, -3.0, 0.05}};
  run.laser_ticks = 4;
  run.laser_ticks_tilted = 1;
  const LaserFigures f = measure_laser(inputs().in(), run, 1);
  EXPECT_DOUBLE_EQ(f.scans_tilted_fraction, 0.25);
  EXPECT_GT(f.agree_1cm, 0.95);
  const nlohmann::json j = to_json(f);
  std::set<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.insert(k);
  EXPECT_EQ(keys, (std::set<std::string>{"laser_rays_per_s", "bullet_raytest_rays_per_s", "laser_speedup_over_raytest",
                                         "laser_raytest_agree_1mm", "laser_raytest_agree_1cm", "laser_raytest_hit_miss_mismatch",
                                         "laser_raytest_max_diff_m", "laser_scans_tilted_fraction"}));
  EXPECT_DOUBLE_EQ(j["laser_speedup_over_raytest"].get<double>(), f.planar_rays_per_s / f.bullet_rays_per_s);
}

}  // namespace
}  // namespace fuselab::bench
