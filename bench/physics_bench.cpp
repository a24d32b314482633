// Physics: one World::step of the Pioneer loaded from its URDF (chassis, two wheels on hinge motors,
// ideal caster) on a ground plane, with the MLCP (Dantzig) solver and with sequential impulses; and the
// robot's link-pose queries the step loop makes (sensor mounts, wheel joint velocities).
//   fuselab_bench --benchmark_filter=Physics --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <memory>

#include "core/files.h"
#include "robot/diff_drive.h"
#include "robot/robot.h"
#include "sim/robot_config.h"

namespace fuselab {
namespace {

struct Rig {
  RobotConfig config;
  RobotModel model;
  std::unique_ptr<World> world;
  std::unique_ptr<Robot> robot;
  std::unique_ptr<DiffDrive> drive;
  explicit Rig(bool sequential_impulse) {
    config = load_robot_config(default_robot_config_path());
    if (sequential_impulse) config.physics.world.solver = WorldConfig::Solver::kSequentialImpulse;
    model = load_urdf(resolve_data_path(config.urdf).string());
    world = std::make_unique<World>(WorldDesc{}, config.physics.world);
    robot = std::make_unique<Robot>(*world, model, config.build);
    drive = std::make_unique<DiffDrive>(*robot, config.drive, 1);
    world->set_pre_tick([this](double dt) { drive->pre_tick(dt); });
    drive->set_command(0.5, 0.3);
    for (int i = 0; i < 300; ++i) world->step(config.physics.dt_s);  // past the ramp, settled on the ground
  }
};

void step(benchmark::State& state, bool sequential_impulse) {
  Rig rig(sequential_impulse);
  for (auto _ : state) rig.world->step(rig.config.physics.dt_s);
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(step, dantzig, false)->Name("Physics/step_dantzig")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(step, sequential_impulse, true)->Name("Physics/step_sequential_impulse")->Unit(benchmark::kMicrosecond);

void link_pose(benchmark::State& state) {
  Rig rig(false);
  const int laser = rig.model.link_index(rig.config.mounts.laser_link);
  for (auto _ : state) benchmark::DoNotOptimize(rig.robot->link_pose(laser));
}
BENCHMARK(link_pose)->Name("Physics/link_pose_laser");

void joint_velocity(benchmark::State& state) {
  Rig rig(false);
  const int j = rig.model.joint_index(rig.config.drive.left_wheel_joint);
  for (auto _ : state) benchmark::DoNotOptimize(rig.robot->joint_velocity(j));
}
BENCHMARK(joint_velocity)->Name("Physics/joint_velocity_wheel");

}  // namespace
}  // namespace fuselab
