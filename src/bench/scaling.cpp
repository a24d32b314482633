#include "bench/scaling.h"

#include <algorithm>

#include "bench/laser.h"
#include "core/format.h"
#include "core/pose2_isometry.h"
#include "core/rng.h"
#include "world/generators.h"
#include "world/sdf_loader.h"

namespace fuselab::bench {

ScalingFigures measure_scaling(const BenchInputs& in, const RunSpec& spec, const std::vector<Eigen::Isometry3d>& X_WL, int reps,
                               const ScalingPlan& plan) {
  ScalingFigures s;
  const Eigen::Isometry3d X_RL = laser_mount(in);
  for (int n : plan.laser_samples) {
    RunSpec r = spec;
    r.config.sensors.laser.samples = n;
    const LaserFigures l = compare_laser(in.world, r.config, X_WL, n, reps);
    ScalingRow& row = s.laser_samples[n];
    row.rtf = repeat_run(r, nullptr, reps).rtf;
    row.laser_rays_per_s = l.planar_rays_per_s;
    row.bullet_raytest_rays_per_s = l.bullet_rays_per_s;
  }
  for (int n : plan.arena_obstacles) {
    ArenaOptions a;
    a.obstacles = n;
    a.size_m = n > 500 ? 40.0 : 20.0;
    const WorldDesc arena = parse_sdf_world(generate_arena(a), "arena" + std::to_string(n));
    RunSpec r = spec;
    r.world = &arena;
    r.start = Pose2{0, 0, 0};
    std::vector<Eigen::Isometry3d> poses;
    Rng rng(11);
    for (int k = 0; k < 400; ++k)
      poses.push_back(isometry(Pose2{rng.uniform(-a.size_m / 2 + 0.5, a.size_m / 2 - 0.5),
                                     rng.uniform(-a.size_m / 2 + 0.5, a.size_m / 2 - 0.5), rng.uniform(-3.14, 3.14)}) *
                      X_RL);
    const LaserFigures l = compare_laser(arena, r.config, poses, r.config.sensors.laser.samples, reps);
    ScalingRow& row = s.arena_obstacles[n];
    row.rtf = repeat_run(r, nullptr, reps).rtf;
    row.laser_rays_per_s = l.planar_rays_per_s;
    row.bullet_raytest_rays_per_s = l.bullet_rays_per_s;
    row.laser_raytest_agree_1cm = l.agree_1cm;
  }
  for (double d : plan.run_length_s) {
    RunSpec r = spec;
    r.duration_s = d;
    const RunSummary f = repeat_run(r, nullptr, reps);
    s.run_length_s[d] = ScalingRow{f.rtf, f.setup_s, 0.0, 0.0, 0.0};
  }
  for (int jobs : plan.jobs) s.jobs[jobs] = measure_parallel(spec, jobs, std::max(1, reps / 2));
  return s;
}

nlohmann::json to_json(const ScalingFigures& f) {
  nlohmann::json s;
  for (const auto& [n, row] : f.laser_samples)
    s["laser_samples"][std::to_string(n)] = {
        {"rtf", row.rtf}, {"laser_rays_per_s", row.laser_rays_per_s}, {"bullet_raytest_rays_per_s", row.bullet_raytest_rays_per_s}};
  for (const auto& [n, row] : f.arena_obstacles)
    s["arena_obstacles"][std::to_string(n)] = {{"rtf", row.rtf},
                                              {"laser_rays_per_s", row.laser_rays_per_s},
                                              {"bullet_raytest_rays_per_s", row.bullet_raytest_rays_per_s},
                                              {"laser_raytest_agree_1cm", row.laser_raytest_agree_1cm}};
  for (const auto& [d, row] : f.run_length_s) s["run_length_s"][format_double(d)] = {{"rtf", row.rtf}, {"setup_s", row.setup_s}};
  for (const auto& [jobs, p] : f.jobs) s["jobs"][std::to_string(jobs)] = to_json(p);
  return s;
}

}  // namespace fuselab::bench
