#pragma once
/// \file The physics figure of `fuselab bench`: the robot loaded from its URDF driven in FuseLab's
/// World by its DiffDrive, against the same bodies in plain Bullet (bench/bullet_baseline.h).
#include <memory>

#include <nlohmann/json.hpp>

#include "bench/bench_inputs.h"
#include "bench/bullet_baseline.h"
#include "robot/diff_drive.h"
#include "robot/robot.h"
#include "world/world.h"

namespace fuselab::bench {

/// FuseLab's side: a World with the ground only, the Robot from the URDF at its build pose and its
/// DiffDrive at the world's pre-tick, commanded to `command` (also the Google Benchmark's rig,
/// bench/physics_bench.cpp).
class DriveRig {
 public:
  DriveRig(const RobotModel& robot, const RobotConfig& config, const DriveCommand& command);
  DriveRig(const DriveRig&) = delete;
  DriveRig& operator=(const DriveRig&) = delete;

  /// `n` physics steps of config.physics.dt_s.
  void step(int n);
  /// The chassis' planar displacement since the rig was built (unit: m).
  double distance_m() const;

  World& world() { return *world_; }
  Robot& robot() { return *robot_; }
  double dt_s() const { return dt_s_; }

 private:
  double dt_s_;
  std::unique_ptr<World> world_;
  std::unique_ptr<Robot> robot_;
  std::unique_ptr<DiffDrive> drive_;
  Eigen::Vector3d p0_;
};

/// `steps` steps of a fresh DriveRig, timed.
DriveFigures fuselab_drive(const RobotModel& robot, const RobotConfig& config, const DriveCommand& command, int steps);

/// The section: medians over repetitions of FuseLab's and plain Bullet's steps per second (interleaved,
/// so that machine noise hits both alike), and the distance each drove (the same drive: a sanity check).
struct PhysicsFigures {
  double fuselab_steps_per_s = 0.0, raw_steps_per_s = 0.0;
  double fuselab_distance_m = 0.0, raw_distance_m = 0.0;
};

/// `reps` drives of `steps` steps at the default DriveCommand (0.5 m/s, 0.3 rad/s) in each.
PhysicsFigures measure_physics(const BenchInputs& in, int steps, int reps);

/// physics_steps_per_s, bullet_raw_steps_per_s, physics_ratio, physics_drive_distance_m,
/// bullet_raw_drive_distance_m.
nlohmann::json to_json(const PhysicsFigures& f);

}  // namespace fuselab::bench
