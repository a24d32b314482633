#pragma once
/// \file The laser figure of `fuselab bench`: FuseLab's planar caster against plain
/// btCollisionWorld::rayTest through the same Laser class, at the demonstration-like run's laser poses.
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "bench/bench_inputs.h"
#include "bench/demo_run.h"

namespace fuselab::bench {

/// Rays per second of both methods (medians over repetitions) and how their noise-free readings agree.
struct LaserFigures {
  double planar_rays_per_s = 0.0, bullet_rays_per_s = 0.0;
  double agree_1mm = 0.0, agree_1cm = 0.0, hit_miss_mismatch = 0.0;  // fractions of the readings
  double max_diff_m = 0.0;  // largest range difference where both hit
  double scans_tilted_fraction = 0.0;  // measure_laser: the run's ticks whose laser was tilted past the planar tolerance
};

/// The laser's mount X_RL: its link's pose in the robot's root frame, as the robot is built.
Eigen::Isometry3d laser_mount(const BenchInputs& in);

/// Scans from every pose of `X_WL` in `world` with `samples` readings, `reps` times each method; then
/// the noise-free comparison. (scans_tilted_fraction stays 0.)
LaserFigures compare_laser(const WorldDesc& world, const RobotConfig& config, const std::vector<Eigen::Isometry3d>& X_WL,
                           int samples, int reps);

/// The section: compare_laser at the laser poses of `run` (a run of `in`'s world), with the config's
/// samples; and the fraction of the run's ticks whose laser was tilted.
LaserFigures measure_laser(const BenchInputs& in, const RunFigures& run, int reps);

/// laser_rays_per_s, bullet_raytest_rays_per_s, laser_speedup_over_raytest, laser_raytest_agree_1mm,
/// laser_raytest_agree_1cm, laser_raytest_hit_miss_mismatch, laser_raytest_max_diff_m,
/// laser_scans_tilted_fraction.
nlohmann::json to_json(const LaserFigures& f);

}  // namespace fuselab::bench
