#include "robot/diff_drive.h"

#include <algorithm>
#include <cmath>

#include "core/angles.h"
#include "core/error.h"
#include "core/format.h"

namespace fuselab {

void DiffDriveConfig::read(YamlMap& m) {
  m.get("left_wheel_joint", left_wheel_joint);
  m.get("right_wheel_joint", right_wheel_joint);
  m.get("wheel_radius_m", wheel_radius_m, 0.0, 10.0);
  m.get("wheel_separation_m", wheel_separation_m, 0.0, 10.0);
  m.get("max_v_mps", max_v_mps, 1e-6, 100.0);
  m.get_deg("max_omega_deg_s", max_omega_radps, 1e-6, 36000.0);
  m.get("accel_mps2", accel_mps2, 1e-6, 1000.0);
  m.get("decel_mps2", decel_mps2, 1e-6, 1000.0);
  m.get_deg("rot_accel_deg_s2", rot_accel_radps2, 1e-6, 1e6);
  m.get("max_wheel_torque_Nm", max_wheel_torque_Nm, 1e-6, 1e6);
  m.get("odom_sigma_lin", odom_sigma_lin, 0.0, 1.0);
  m.get("odom_sigma_ang", odom_sigma_ang, 0.0, 1.0);
}

void DiffDriveConfig::validate(const std::string& file) const {
  if (left_wheel_joint == right_wheel_joint) throw InputError(file, 0, "drive: the left and right wheel joints are the same");
}

DiffDrive::DiffDrive(Robot& robot, const DiffDriveConfig& config, std::uint64_t seed)
    : robot_(robot), config_(config), rng_(seed) {
  const RobotModel& model = robot_.model();
  left_ = model.joint_index(config_.left_wheel_joint);
  right_ = model.joint_index(config_.right_wheel_joint);
  if (left_ < 0) throw InputError(model.file, 0, "drive: the robot has no joint '" + config_.left_wheel_joint + "'");
  if (right_ < 0) throw InputError(model.file, 0, "drive: the robot has no joint '" + config_.right_wheel_joint + "'");
  for (int j : {left_, right_}) {
    const RobotJoint& J = model.joints[static_cast<std::size_t>(j)];
    if (J.type != JointType::kContinuous && J.type != JointType::kRevolute)
      throw InputError(model.file, J.line, "drive: wheel joint '" + J.name + "' must be continuous");
    if (robot_.is_kinematic(j)) throw InputError(model.file, J.line, "drive: wheel joint '" + J.name + "' is kinematic");
  }
  r_ = config_.wheel_radius_m;
  if (r_ <= 0) {
    const RobotLink& wheel = model.links[static_cast<std::size_t>(model.joints[static_cast<std::size_t>(left_)].child)];
    for (const auto& c : wheel.collisions)
      if (c.geometry.type == GeometryType::kCylinder || c.geometry.type == GeometryType::kSphere) r_ = c.geometry.radius;
    if (r_ <= 0)
      throw InputError(model.file, wheel.line, "drive: cannot tell the wheel radius of link '" + wheel.name +
                                                   "' (no cylinder collision): set drive.wheel_radius_m");
  }
  b_ = config_.wheel_separation_m;
  if (b_ <= 0) {
    const Eigen::Vector3d pl = model.X_root_link(model.joints[static_cast<std::size_t>(left_)].child).translation();
    const Eigen::Vector3d pr = model.X_root_link(model.joints[static_cast<std::size_t>(right_)].child).translation();
    b_ = (pl - pr).norm();
    if (b_ <= 0) throw InputError(model.file, 0, "drive: the wheel joints coincide");
  }
  reset(Pose2{});
}

void DiffDrive::set_command(double v, double w) {
  v_cmd_ = std::clamp(v, -config_.max_v_mps, config_.max_v_mps);
  w_cmd_ = std::clamp(w, -config_.max_omega_radps, config_.max_omega_radps);
}

void DiffDrive::reset(const Pose2& start) {
  v_cmd_ = w_cmd_ = v_set_ = w_set_ = 0.0;
  odom_ = Odometry{start, 0.0, 0.0};
}

void DiffDrive::start_moving(double v, double w) {
  set_command(v, w);
  v_set_ = v_cmd_;
  w_set_ = w_cmd_;
  robot_.set_planar_velocity(v_set_, w_set_);
  robot_.add_joint_rate(left_, (v_set_ - 0.5 * w_set_ * b_) / r_);
  robot_.add_joint_rate(right_, (v_set_ + 0.5 * w_set_ * b_) / r_);
  odom_.v_mps = v_set_;
  odom_.omega_radps = w_set_;
}

void DiffDrive::pre_tick(double dt) {
  // odometry over the tick that just ended, from the wheels' measured joint velocities
  const double wl = robot_.joint_velocity(left_), wr = robot_.joint_velocity(right_);
  double dl = wl * r_ * dt, dr = wr * r_ * dt;
  if (config_.odom_sigma_lin > 0) {
    dl += rng_.normal() * config_.odom_sigma_lin * std::sqrt(std::abs(dl));
    dr += rng_.normal() * config_.odom_sigma_lin * std::sqrt(std::abs(dr));
  }
  const double ds = 0.5 * (dl + dr);
  double dth = (dr - dl) / b_;
  if (config_.odom_sigma_ang > 0) dth += rng_.normal() * config_.odom_sigma_ang * std::sqrt(std::abs(dth));
  const double mid = odom_.pose.yaw + 0.5 * dth;
  odom_.pose.x += ds * std::cos(mid);
  odom_.pose.y += ds * std::sin(mid);
  odom_.pose.yaw = wrap_angle(odom_.pose.yaw + dth);
  odom_.v_mps = ds / dt;
  odom_.omega_radps = dth / dt;

  // ramp the setpoint at the acceleration limits (decelerating when the speed magnitude falls)
  const bool slowing = std::abs(v_cmd_) < std::abs(v_set_) || v_cmd_ * v_set_ < 0;
  const double dv_max = (slowing ? config_.decel_mps2 : config_.accel_mps2) * dt;
  v_set_ += std::clamp(v_cmd_ - v_set_, -dv_max, dv_max);
  const double dw_max = config_.rot_accel_radps2 * dt;
  w_set_ += std::clamp(w_cmd_ - w_set_, -dw_max, dw_max);
  const double left = (v_set_ - w_set_ * b_ / 2) / r_;
  const double right = (v_set_ + w_set_ * b_ / 2) / r_;
  robot_.set_joint_motor(left_, left, config_.max_wheel_torque_Nm, dt);
  robot_.set_joint_motor(right_, right, config_.max_wheel_torque_Nm, dt);
}

}  // namespace fuselab
