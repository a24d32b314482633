#include "bench/laser.h"

#include <algorithm>
#include <cmath>

#include "core/pose2_isometry.h"
#include "core/stats.h"
#include "core/stopwatch.h"
#include "robot/robot.h"
#include "sensors/laser.h"

namespace fuselab::bench {

Eigen::Isometry3d laser_mount(const BenchInputs& in) {
  World w(WorldDesc{}, in.config.physics.world);
  Robot robot(w, in.robot, in.config.build);
  return robot.root_pose().inverse() * robot.link_pose(in.config.mounts.laser_link);
}

LaserFigures compare_laser(const WorldDesc& world, const RobotConfig& config, const std::vector<Eigen::Isometry3d>& X_WL,
                           int samples, int reps) {
  World w(world, config.physics.world);
  LaserConfig planar_cfg = config.sensors.laser;
  planar_cfg.samples = samples;
  LaserConfig bullet_cfg = planar_cfg;
  bullet_cfg.use_bullet_raytest = true;
  Laser planar(w, planar_cfg, 7), bullet(w, bullet_cfg, 7);
  LaserScan a, b;
  planar.scan(X_WL.front(), 0.0, a);  // builds the caster's grid outside the timing
  std::vector<double> rp, rb;
  const double rays = static_cast<double>(X_WL.size()) * samples;
  for (int r = 0; r < reps; ++r) {
    Stopwatch clock;
    for (const auto& X : X_WL) planar.scan(X, 0.0, a);
    rp.push_back(rays / clock.seconds());
    clock.restart();
    for (const auto& X : X_WL) bullet.scan(X, 0.0, b);
    rb.push_back(rays / clock.seconds());
  }
  // same hits: noise-free lasers, both hit within 1 mm (1 cm) or both miss
  planar_cfg.noise_sigma_m = bullet_cfg.noise_sigma_m = 0.0;
  planar_cfg.range_resolution_m = bullet_cfg.range_resolution_m = 0.0;
  Laser pa(w, planar_cfg, 7), pb(w, bullet_cfg, 7);
  LaserFigures f;
  for (const auto& X : X_WL) {
    pa.scan(X, 0.0, a);
    pb.scan(X, 0.0, b);
    for (std::size_t i = 0; i < a.size(); ++i) {
      const bool ha = a.range_m[i] < a.max_range_m, hb = b.range_m[i] < b.max_range_m;
      const double d = std::abs(a.range_m[i] - b.range_m[i]);
      f.agree_1mm += d <= 1e-3 ? 1 : 0;
      f.agree_1cm += d <= 1e-2 ? 1 : 0;
      f.hit_miss_mismatch += ha != hb ? 1 : 0;
      if (ha && hb) f.max_diff_m = std::max(f.max_diff_m, d);
    }
  }
  f.agree_1mm /= rays;
  f.agree_1cm /= rays;
  f.hit_miss_mismatch /= rays;
  f.planar_rays_per_s = median(rp);
  f.bullet_rays_per_s = median(rb);
  return f;
}

LaserFigures measure_laser(const BenchInputs& in, const RunFigures& run, int reps) {
  const Eigen::Isometry3d X_RL = laser_mount(in);
  std::vector<Eigen::Isometry3d> X_WL;
  for (const Pose2& p : run.poses) X_WL.push_back(isometry(p) * X_RL);
  LaserFigures f = compare_laser(in.world, in.config, X_WL, in.config.sensors.laser.samples, reps);
  f.scans_tilted_fraction = run.laser_ticks_tilted / run.laser_ticks;
  return f;
}

nlohmann::json to_json(const LaserFigures& f) {
  return {{"laser_rays_per_s", f.planar_rays_per_s},
          {"bullet_raytest_rays_per_s", f.bullet_rays_per_s},
          {"laser_speedup_over_raytest", f.planar_rays_per_s / f.bullet_rays_per_s},
          {"laser_raytest_agree_1mm", f.agree_1mm},
          {"laser_raytest_agree_1cm", f.agree_1cm},
          {"laser_raytest_hit_miss_mismatch", f.hit_miss_mismatch},
          {"laser_raytest_max_diff_m", f.max_diff_m},
          {"laser_scans_tilted_fraction", f.scans_tilted_fraction}};
}

}  // namespace fuselab::bench
