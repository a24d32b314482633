#pragma once
/// \file The plain-Bullet baseline of the physics figure (docs/performance.md): the robot's bodies and
/// hinges copied into a btDiscreteDynamicsWorld built by hand, with no FuseLab class in its step.
#include "robot/robot_model.h"
#include "sim/robot_config.h"

namespace fuselab::bench {

/// The drive's set point, ramped at the robot config's acceleration limits.
struct DriveCommand {
  double v_mps = 0.5;         ///< forward speed (unit: m/s)
  double omega_radps = 0.3;   ///< turn rate (unit: rad/s)
};

/// What a drive of `steps` physics steps measured.
struct DriveFigures {
  double steps_per_s = 0.0;  ///< physics steps per wall second
  double distance_m = 0.0;   ///< the chassis' planar displacement from its start (unit: m)
};

/// Plain Bullet: a btDiscreteDynamicsWorld with the same solver (MLCP Dantzig or sequential impulse),
/// a ground plane, copies of the robot's rigid bodies (same mass, inertia, child shapes, pose,
/// friction, per-part friction table), the same hinges, and hinge motors ramped to `command` in a
/// tick callback as DiffDrive does; `steps` steps of config.physics.dt_s. Throws RunError when the
/// robot has a joint that is not a hinge or no wheel hinges.
DriveFigures bullet_baseline_drive(const RobotModel& robot, const RobotConfig& config, const DriveCommand& command, int steps);

}  // namespace fuselab::bench
