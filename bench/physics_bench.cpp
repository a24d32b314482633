// Physics: one World::step of the Pioneer loaded from its URDF (chassis, two wheels on hinge motors,
// ideal caster) on a ground plane, with the MLCP (Dantzig) solver and with sequential impulses; and the
// robot's link-pose queries the step loop makes (sensor mounts, wheel joint velocities). The rig is the
// one `fuselab bench` times (bench/physics.h).
//   fuselab_bench --benchmark_filter=Physics --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "bench/physics.h"

namespace fuselab {
namespace {

bench::DefaultRobot robot_with_solver(bool sequential_impulse) {
  bench::DefaultRobot r = bench::load_default_robot();
  if (sequential_impulse) r.config.physics.world.solver = WorldConfig::Solver::kSequentialImpulse;
  return r;
}

// The default robot driving at 0.5 m/s, 0.3 rad/s, past its ramp and settled on the ground.
struct Rig {
  bench::DefaultRobot robot;
  bench::DriveRig rig;
  explicit Rig(bool sequential_impulse)
      : robot(robot_with_solver(sequential_impulse)), rig(robot.model, robot.config, bench::DriveCommand{0.5, 0.3}) {
    rig.step(300);
  }
};

void step(benchmark::State& state, bool sequential_impulse) {
  Rig r(sequential_impulse);
  for (auto _ : state) r.rig.step(1);
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(step, dantzig, false)->Name("Physics/step_dantzig")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(step, sequential_impulse, true)->Name("Physics/step_sequential_impulse")->Unit(benchmark::kMicrosecond);

void link_pose(benchmark::State& state) {
  Rig r(false);
  const int laser = r.robot.model.link_index(r.robot.config.mounts.laser_link);
  for (auto _ : state) benchmark::DoNotOptimize(r.rig.robot().link_pose(laser));
}
BENCHMARK(link_pose)->Name("Physics/link_pose_laser");

void joint_velocity(benchmark::State& state) {
  Rig r(false);
  const int j = r.robot.model.joint_index(r.robot.config.drive.left_wheel_joint);
  for (auto _ : state) benchmark::DoNotOptimize(r.rig.robot().joint_velocity(j));
}
BENCHMARK(joint_velocity)->Name("Physics/joint_velocity_wheel");

}  // namespace
}  // namespace fuselab
