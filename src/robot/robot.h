#pragma once
/// \file A URDF robot built into a Bullet World: one rigid body per group of links joined by fixed
/// (or kinematic) joints, a hinge per continuous/revolute joint, a slider per prismatic joint.
///
/// Bodies are placed at their centre of mass with principal axes (Bullet's convention). Links
/// joined by a joint listed in RobotBuildOptions::kinematic_joints are not simulated: they ride on
/// their parent's body and their position is set directly (the PTZ head: a few hundred grams on a
/// 14 kg robot, whose pose matters to the camera, not to the dynamics).
#include <btBulletDynamicsCommon.h>

#include <memory>
#include <string>
#include <vector>

#include "robot/robot_model.h"
#include "world/world.h"

namespace fuselab {

struct RobotBuildOptions {
  std::vector<std::string> kinematic_joints;               ///< movable joints whose position is set directly
  Eigen::Isometry3d X_W_root = Eigen::Isometry3d::Identity();  ///< initial pose of the root link
  double friction = 0.9;                                   ///< Coulomb friction of every link
  std::vector<std::pair<std::string, double>> link_friction;  ///< per-link friction of its collisions (name, mu)
  /// Rotor inertia reflected through a joint's gearbox, added to the child body about the joint axis
  /// (MuJoCo's `armature`): (joint name, kg m²).
  std::vector<std::pair<std::string, double>> joint_armature;
  /// A rolling wheel's contact points farther from the ground than this are left out of the solve
  /// (Bullet's contact processing threshold on the wheel's body; unit: m). Bullet keeps up to four
  /// points in a manifold, and on a rolling wheel the older ones have turned up off the ground; they
  /// cannot touch it before this step's lowest point does, yet each added three rows to the MLCP.
  /// Any value above Bullet's contact breaking distance (2.8 mm for this wheel) keeps every point.
  double wheel_contact_threshold_m = 0.0005;
};

class Robot {
 public:
  Robot(World& world, const RobotModel& model, const RobotBuildOptions& options = {});
  ~Robot();
  Robot(const Robot&) = delete;
  Robot& operator=(const Robot&) = delete;

  const RobotModel& model() const { return model_; }
  World& world() { return world_; }

  /// Pose of a link in W, kinematic joints at their current positions.
  Eigen::Isometry3d link_pose(int link) const;
  Eigen::Isometry3d link_pose(const std::string& link_name) const;
  /// Pose of the root link (base_link) in W.
  Eigen::Isometry3d root_pose() const { return link_pose(model_.root); }
  /// Velocity of the root link's origin in W (unit: m/s) and the root body's angular velocity (rad/s).
  Eigen::Vector3d root_linear_velocity() const;
  Eigen::Vector3d root_angular_velocity() const;

  /// Joint position (rad or m; continuous joints unwrapped by the caller from velocity) and velocity.
  double joint_position(int joint) const;
  double joint_velocity(int joint) const;
  /// Velocity motor on a simulated joint: target (rad/s or m/s), effort limit (N m or N), held until changed.
  void set_joint_motor(int joint, double target_velocity, double max_effort, double dt_s);
  /// Position of a kinematic joint, clamped to its limits (unit: rad or m).
  void set_kinematic_position(int joint, double q);
  bool is_kinematic(int joint) const;

  /// Puts the robot at X_W_root with every joint at 0 and every body at rest.
  void reset(const Eigen::Isometry3d& X_W_root);
  /// Every body moves with the root as one rigid body driving in the floor plane: forward at v along
  /// the root's x axis, turning at omega about W's z (unit: m/s, rad/s). Joint rates are then 0.
  void set_planar_velocity(double v_mps, double omega_radps);
  /// Adds `rate` about a revolute or continuous joint's axis to its child body's angular velocity,
  /// so that joint_velocity(joint) grows by `rate` (unit: rad/s).
  void add_joint_rate(int joint, double rate);

  /// Simulated bodies, body of a link.
  const std::vector<btRigidBody*>& bodies() const { return bodies_; }
  btRigidBody* body_of_link(int link) const { return bodies_[static_cast<std::size_t>(link_body_[static_cast<std::size_t>(link)])]; }
  /// Total mass (unit: kg).
  double mass_kg() const { return mass_kg_; }

 private:
  Eigen::Isometry3d X_group_link(int link) const;  // link in its group root's frame (kinematic q applied)
  Eigen::Isometry3d joint_motion(int joint, double q) const;

  World& world_;
  RobotModel model_;
  std::vector<int> link_group_root_;       // per link: the link heading its body
  std::vector<int> link_body_;             // per link: index into bodies_
  std::vector<Eigen::Isometry3d> X_body_root_;  // per body: group-root link frame in the body (CoM) frame
  std::vector<btRigidBody*> bodies_;
  std::vector<btTypedConstraint*> joint_constraints_;  // per joint; null for fixed/kinematic
  std::vector<Eigen::Vector3d> joint_axis_child_;     // per joint: axis in the child link frame
  std::vector<char> kinematic_;
  std::vector<double> kinematic_q_;
  double mass_kg_ = 0.0;
};

}  // namespace fuselab
