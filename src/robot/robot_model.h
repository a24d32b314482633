#pragma once
/// \file A robot as its URDF describes it, independent of the physics engine: links with inertia,
/// collision and visual geometry, and the joints between them.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "world/world_desc.h"

namespace fuselab {

enum class JointType { kFixed, kContinuous, kRevolute, kPrismatic };

struct RobotLink {
  std::string name;
  double mass_kg = 0.0;                                    ///< (unit: kg); 0 for a frame-only link
  Eigen::Isometry3d X_LI = Eigen::Isometry3d::Identity();  ///< inertial frame in the link frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();       ///< inertia tensor in the inertial frame (unit: kg m²)
  std::vector<CollisionDesc> collisions;                   ///< poses in the link frame
  std::vector<VisualDesc> visuals;                         ///< poses in the link frame
  int line = 0;                                            ///< line of <link> in the file
};

struct RobotJoint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent = -1;                                          ///< link index
  int child = -1;                                           ///< link index
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();   ///< joint frame in the parent link frame
  Eigen::Vector3d axis{1, 0, 0};                            ///< unit axis in the joint frame
  double lower = 0.0, upper = 0.0;                          ///< limits (unit: rad or m), revolute/prismatic
  double effort = 0.0;                                      ///< (unit: N m or N); 0 when not given
  double velocity = 0.0;                                    ///< (unit: rad/s or m/s); 0 when not given
  int line = 0;
};

struct RobotModel {
  std::string name;
  std::string file;
  std::vector<RobotLink> links;    ///< in file order
  std::vector<RobotJoint> joints;  ///< in file order
  int root = -1;                   ///< the link that is no joint's child

  int link_index(const std::string& name) const;
  int joint_index(const std::string& name) const;
  /// Pose of a link in the root frame with every movable joint at 0.
  Eigen::Isometry3d X_root_link(int link) const;
  /// The joint whose child is `link`, or -1 for the root.
  int parent_joint(int link) const;
  /// The xy box of every collision shape with the joints at 0, in the root frame (unit: m).
  Eigen::AlignedBox2d footprint() const;
};

/// Loads a URDF file. Meshes named `package://PKG/rest` resolve through `search_path` folders (each
/// holding PKG/), then $FUSELAB_RESOURCE_PATH, then data_dir()/models; relative names resolve from
/// the URDF's folder. Every problem throws InputError(file, line, message): malformed or truncated XML,
/// a joint naming a missing link, a missing mesh, an unknown geometry, non-numeric or non-positive
/// sizes, masses or inertias that are not positive definite, limits with lower > upper, a link tree
/// with no single root or a loop.
RobotModel load_urdf(const std::string& path, const std::vector<std::string>& search_path = {});
/// The same from text; `file` names it in messages and anchors relative paths.
RobotModel parse_urdf(const std::string& text, const std::string& file, const std::vector<std::string>& search_path = {});

}  // namespace fuselab
