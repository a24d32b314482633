#pragma once
/// \file Differential drive: (v, ω) → wheel velocity motors, with speed and acceleration limits, and
/// wheel odometry beside ground truth.
///
/// Kinematics: ω_L = (v − ω b/2)/r, ω_R = (v + ω b/2)/r with wheel radius r and separation b read
/// from the robot model. Accelerations are limited on the commanded (v, ω) at every physics tick.
/// Motor torque: the limit must reach the top speed against rolling losses and give the default
/// acceleration with a wide margin, yet stay below what the tyres can transmit (μ m g r / 2 per
/// wheel ≈ 0.9·14.9 kg·9.81·0.0975/2 ≈ 6.4 N m) so that a blocked robot spins its wheels rather than
/// climbing walls: 5 N m a wheel (docs/robot.md).
#include <string>

#include "core/pose2.h"
#include "core/rng.h"
#include "core/yaml.h"
#include "robot/robot.h"

namespace fuselab {

struct DiffDriveConfig {
  std::string left_wheel_joint = "left_wheel_joint";
  std::string right_wheel_joint = "right_wheel_joint";
  double wheel_radius_m = 0.0;       ///< 0: from the wheel link's collision cylinder (unit: m)
  double wheel_separation_m = 0.0;   ///< 0: from the wheel joints' origins (unit: m)
  double max_v_mps = 1.2;            ///< Pioneer 3-DX spec sheet top speed (unit: m/s)
  double max_omega_radps = 5.235987755982989;  ///< 300 °/s, spec sheet (unit: rad/s)
  double accel_mps2 = 0.3;           ///< ARIA p3dx.p TransAccel 300 mm/s² (unit: m/s²)
  double decel_mps2 = 0.3;           ///< ARIA p3dx.p TransDecel 300 mm/s² (unit: m/s²)
  double rot_accel_radps2 = 1.7453292519943295;  ///< ARIA p3dx.p RotAccel 100 °/s² (unit: rad/s²)
  double max_wheel_torque_Nm = 5.0;  ///< per wheel motor (unit: N m), see the file comment
  double odom_sigma_lin = 0.0;       ///< odometry noise: σ of each wheel's travel, per metre travelled (unit: 1)
  double odom_sigma_ang = 0.0;       ///< odometry noise on heading: σ per radian turned (unit: 1)

  void read(YamlMap& m);
  void validate(const std::string& file) const;
};

/// Odometry estimate in its own frame (starting at the robot's start pose).
struct Odometry {
  Pose2 pose;
  double v_mps = 0.0;
  double omega_radps = 0.0;
};

class DiffDrive {
 public:
  DiffDrive(Robot& robot, const DiffDriveConfig& config, std::uint64_t seed);

  /// The commanded body velocity; clamped to the speed limits (unit: m/s, rad/s).
  void set_command(double v_mps, double omega_radps);
  /// Called before every physics tick (World's pre-tick): ramps the setpoint at the acceleration
  /// limits, sets the wheel motors, and integrates odometry over the last tick.
  void pre_tick(double dt_s);
  /// Resets the setpoint, odometry (to `start`) and motors.
  void reset(const Pose2& start);
  /// The robot already drives at (v, omega): the bodies move so (Robot::set_planar_velocity), the wheels
  /// turn at the rates that roll without slipping, and the setpoint and command are (v, omega), so the
  /// ramps start from there (unit: m/s, rad/s).
  void start_moving(double v_mps, double omega_radps);

  double wheel_radius_m() const { return r_; }
  double wheel_separation_m() const { return b_; }
  double setpoint_v() const { return v_set_; }
  double setpoint_omega() const { return w_set_; }
  double command_v() const { return v_cmd_; }
  double command_omega() const { return w_cmd_; }
  const Odometry& odometry() const { return odom_; }
  const DiffDriveConfig& config() const { return config_; }

 private:
  Robot& robot_;
  DiffDriveConfig config_;
  Rng rng_;
  int left_ = -1, right_ = -1;
  double r_ = 0.0, b_ = 0.0;
  double v_cmd_ = 0.0, w_cmd_ = 0.0, v_set_ = 0.0, w_set_ = 0.0;
  Odometry odom_;
};

}  // namespace fuselab
