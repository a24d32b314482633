#include "bench/physics.h"

#include <vector>

#include "core/stats.h"
#include "core/stopwatch.h"

namespace fuselab::bench {

DriveRig::DriveRig(const RobotModel& robot, const RobotConfig& config, const DriveCommand& command)
    : dt_s_(config.physics.dt_s),
      world_(std::make_unique<World>(WorldDesc{}, config.physics.world)),
      robot_(std::make_unique<Robot>(*world_, robot, config.build)),
      drive_(std::make_unique<DiffDrive>(*robot_, config.drive, 1)) {
  DiffDrive* drive = drive_.get();
  world_->set_pre_tick([drive](double dt) { drive->pre_tick(dt); });
  drive_->set_command(command.v_mps, command.omega_radps);
  p0_ = robot_->root_pose().translation();
}

void DriveRig::step(int n) {
  for (int i = 0; i < n; ++i) world_->step(dt_s_);
}

double DriveRig::distance_m() const { return (robot_->root_pose().translation() - p0_).head<2>().norm(); }

DriveFigures fuselab_drive(const RobotModel& robot, const RobotConfig& config, const DriveCommand& command, int steps) {
  DriveRig rig(robot, config, command);
  const Stopwatch clock;
  rig.step(steps);
  const double wall = clock.seconds();
  DriveFigures f;
  f.distance_m = rig.distance_m();
  f.steps_per_s = steps / wall;
  return f;
}

PhysicsFigures measure_physics(const BenchInputs& in, int steps, int reps) {
  PhysicsFigures f;
  std::vector<double> a, b;
  for (int r = 0; r < reps; ++r) {  // interleaved, so that machine noise hits both alike
    const DriveFigures fl = fuselab_drive(in.robot, in.config, DriveCommand{}, steps);
    const DriveFigures raw = bullet_baseline_drive(in.robot, in.config, DriveCommand{}, steps);
    a.push_back(fl.steps_per_s);
    b.push_back(raw.steps_per_s);
    f.fuselab_distance_m = fl.distance_m;
    f.raw_distance_m = raw.distance_m;
  }
  f.fuselab_steps_per_s = median(a);
  f.raw_steps_per_s = median(b);
  return f;
}

nlohmann::json to_json(const PhysicsFigures& f) {
  return {{"physics_steps_per_s", f.fuselab_steps_per_s},
          {"bullet_raw_steps_per_s", f.raw_steps_per_s},
          {"physics_ratio", f.fuselab_steps_per_s / f.raw_steps_per_s},
          {"physics_drive_distance_m", f.fuselab_distance_m},
          {"bullet_raw_drive_distance_m", f.raw_distance_m}};
}

}  // namespace fuselab::bench
