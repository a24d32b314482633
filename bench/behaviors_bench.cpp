// Behavior computation on a 181-reading LMS-200 scan in a 1 m corridor, and fusion + mapping.
#include <benchmark/benchmark.h>

#include <cmath>

#include "behaviors/avoid.h"
#include "behaviors/command_mapping.h"
#include "behaviors/fusion.h"
#include "behaviors/wander.h"
#include "core/angles.h"

namespace fuselab {
namespace {

Perception corridor_scan_181() {
  Perception p;
  p.laser.time_s = 0.0;
  for (int k = -90; k <= 90; ++k) {
    const double b = deg_to_rad(k);
    const double s = std::abs(std::sin(b));
    p.laser.bearing_rad.push_back(b);
    p.laser.range_m.push_back(s > 0.0 ? std::min(8.0, 0.5 / s) : 8.0);
  }
  return p;
}

void BM_AvoidScan181(benchmark::State& state) {
  const Perception p = corridor_scan_181();
  AvoidBehavior avoid;
  for (auto _ : state) benchmark::DoNotOptimize(avoid.compute(p));
  state.SetItemsProcessed(state.iterations() * 181);
}
BENCHMARK(BM_AvoidScan181);

void BM_WanderScan181(benchmark::State& state) {
  const Perception p = corridor_scan_181();
  WanderBehavior wander;
  for (auto _ : state) benchmark::DoNotOptimize(wander.compute(p));
  state.SetItemsProcessed(state.iterations() * 181);
}
BENCHMARK(BM_WanderScan181);

void BM_AvoidWanderFuseMap181(benchmark::State& state) {
  const Perception p = corridor_scan_181();
  AvoidBehavior avoid;
  WanderBehavior wander;
  const CommandMapping mapping;
  const std::vector<double> w = {1.0, 3.3};
  std::vector<Vec2> v(2);
  for (auto _ : state) {
    v[0] = avoid.compute(p);
    v[1] = wander.compute(p);
    benchmark::DoNotOptimize(mapping.map(fuse(v, w)));
  }
}
BENCHMARK(BM_AvoidWanderFuseMap181);

}  // namespace
}  // namespace fuselab
