#pragma once
/// \file `fuselab bench --scaling`: how the figures grow with the laser's samples, the number of
/// obstacles, the run's length and the number of parallel jobs (docs/performance.md).
#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "bench/bench_inputs.h"
#include "bench/demo_run.h"
#include "bench/parallel.h"

namespace fuselab::bench {

struct ScalingRow {
  double rtf = 0.0, setup_s = 0.0;
  double laser_rays_per_s = 0.0, bullet_raytest_rays_per_s = 0.0, laser_raytest_agree_1cm = 0.0;
};

/// What is measured at each size (the rows' keys as the JSON gives them).
struct ScalingPlan {
  std::vector<int> laser_samples = {181, 361, 721};
  std::vector<int> arena_obstacles = {10, 100, 1000};
  std::vector<double> run_length_s = {10.0, 40.0, 160.0};
  std::vector<int> jobs = {1, 2, 4};
};

struct ScalingFigures {
  std::map<int, ScalingRow> laser_samples;    ///< rtf, laser and rayTest rays/s at each sample count
  std::map<int, ScalingRow> arena_obstacles;  ///< the same and the 1 cm agreement, in generated arenas
  std::map<double, ScalingRow> run_length_s;  ///< rtf and setup time at each run length
  std::map<int, ParallelFigures> jobs;        ///< measure_parallel at each number of jobs
};

/// `spec` is the camera-off run from --start; X_WL the laser poses of its first run (the laser-samples
/// rows scan from them). Arena rows run from the arena's centre and scan from 400 random poses.
ScalingFigures measure_scaling(const BenchInputs& in, const RunSpec& spec, const std::vector<Eigen::Isometry3d>& X_WL, int reps,
                               const ScalingPlan& plan = ScalingPlan{});

/// {"laser_samples": {n: {rtf, laser_rays_per_s, bullet_raytest_rays_per_s}}, "arena_obstacles": {n: {…,
/// laser_raytest_agree_1cm}}, "run_length_s": {s: {rtf, setup_s}}, "jobs": {n: {sim_s_per_wall_s}}}.
nlohmann::json to_json(const ScalingFigures& f);

}  // namespace fuselab::bench
