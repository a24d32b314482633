#pragma once
/// \file A planar pose as a 3-D rigid transform (Eigen), for the code that places bodies, sensors
/// and cameras from a Pose2. Kept out of core/pose2.h so that the planar math does not pull in Eigen.
#include <Eigen/Geometry>

#include "core/pose2.h"

namespace fuselab {

/// The transform of `p` lifted to height `z`: a rotation of p.yaw about +z, then (p.x, p.y, z).
inline Eigen::Isometry3d isometry(const Pose2& p, double z = 0.0) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(p.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(p.x, p.y, z);
  return X;
}

}  // namespace fuselab
