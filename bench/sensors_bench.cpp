// Sensor benchmarks: rays/s of the planar caster vs plain btCollisionWorld::rayTest through the same
// Laser class (LaserConfig::use_bullet_raytest), on a corridor world and arenas of 10/100/1000 random
// obstacles built here by hand; scans/s at 181/361/721 readings; one sonar ring cycle.
//   fuselab_bench --benchmark_filter='Laser|Sonar' --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "core/angles.h"
#include "core/rng.h"
#include "sensors/laser.h"
#include "sensors/sonar.h"
#include "support/test_worlds.h"

namespace fuselab {
namespace {

struct Scene {
  std::unique_ptr<World> world;
  std::vector<Eigen::Isometry3d> poses;  // free laser poses
};

Scene make_scene(int which) {
  Scene s;
  const int n = which == 1 ? 10 : which == 2 ? 100 : 1000;
  s.world = std::make_unique<World>(which == 0 ? test::corridor_room() : test::random_arena(n, 100 + n, 0.0, 0.0));
  const double half = which == 0 ? 7.5 : std::max(5.0, std::sqrt(n * 2.0)) * 0.9;
  Rng rng(5);
  while (s.poses.size() < 64) {
    const double x = rng.uniform(-half, half), y = rng.uniform(-half * (which == 0 ? 0.75 : 1.0), half * (which == 0 ? 0.75 : 1.0));
    const RayHit probe = bullet_ray(s.world->bullet(), {x, y, 3.0}, {x, y, 0.3}, kRayMask);
    if (!probe.hit()) s.poses.push_back(test::pose(x, y, 0.3, rng.uniform(-kPi, kPi)));
  }
  return s;
}

Scene& scene(int which) {
  static Scene scenes[4];
  if (!scenes[which].world) scenes[which] = make_scene(which);
  return scenes[which];
}

const char* kWorldNames[4] = {"corridor", "arena10", "arena100", "arena1000"};

// Args: world (0 corridor, 1..3 arenas of 10/100/1000), method (0 planar caster, 1 plain rayTest), samples.
void BM_LaserScan(benchmark::State& state) {
  Scene& s = scene(static_cast<int>(state.range(0)));
  LaserConfig c;
  c.use_bullet_raytest = state.range(1) == 1;
  c.noise_sigma_m = 0.0;  // ray casting only: the same noise cost would be added to both methods
  c.samples = static_cast<int>(state.range(2));
  Laser laser(*s.world, c, 1);
  LaserScan out;
  std::size_t k = 0;
  for (auto _ : state) {
    laser.scan(s.poses[k++ % s.poses.size()], 0.0, out);
    benchmark::DoNotOptimize(out.range_m.data());
  }
  state.counters["rays_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()) * c.samples, benchmark::Counter::kIsRate);
  state.counters["scans_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(std::string(kWorldNames[state.range(0)]) + (c.use_bullet_raytest ? " rayTest" : " planar"));
}
BENCHMARK(BM_LaserScan)
    ->ArgsProduct({{0, 1, 2, 3}, {0, 1}, {181}})
    ->ArgsProduct({{0}, {0, 1}, {361, 721}})
    ->Unit(benchmark::kMicrosecond);

// One ring cycle: 16 transducers × rays_per_cone rays, the Pioneer's ring poses (docs/robot.md).
void BM_SonarCycle(benchmark::State& state) {
  Scene& s = scene(static_cast<int>(state.range(0)));
  SonarConfig c;
  c.rays_per_cone = static_cast<int>(state.range(1));
  SonarRing ring(*s.world, c, 1);
  static const double kRing[16][3] = {{69, 136, 90},     {114, 119, 50},    {148, 78, 30},     {166, 27, 10},
                                      {166, -27, -10},   {148, -78, -30},   {114, -119, -50},  {69, -136, -90},
                                      {-157, -136, -90}, {-203, -119, -130}, {-237, -78, -150}, {-255, -27, -170},
                                      {-255, 27, 170},   {-237, 78, 150},   {-203, 119, 130},  {-157, 136, 90}};
  std::vector<Eigen::Isometry3d> X(16);
  SonarScan out;
  std::size_t k = 0;
  for (auto _ : state) {
    const Eigen::Isometry3d& X_WR = s.poses[k++ % s.poses.size()];
    for (int i = 0; i < 16; ++i) X[i] = X_WR * test::pose(kRing[i][0] / 1000, kRing[i][1] / 1000, 0.0, deg_to_rad(kRing[i][2]));
    ring.scan(X, 0.0, out);
    benchmark::DoNotOptimize(out.range_m.data());
  }
  state.counters["cycles_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(kWorldNames[state.range(0)]);
}
BENCHMARK(BM_SonarCycle)->ArgsProduct({{0, 3}, {1, 5}})->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace fuselab
