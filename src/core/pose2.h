#pragma once
/// \file Planar rigid transforms. X_AB is the pose of frame B in frame A.
#include <cmath>

#include "core/angles.h"
#include "core/vec2.h"

namespace fuselab {

/// A planar pose (x, y, yaw): position in metres, yaw in radians counter-clockwise.
struct Pose2 {
  double x = 0.0;    ///< (unit: metres)
  double y = 0.0;    ///< (unit: metres)
  double yaw = 0.0;  ///< (unit: radians)

  Vec2 position() const { return {x, y}; }
  /// Maps a point given in this pose's frame into the parent frame.
  Vec2 transform_point(Vec2 p) const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    return {x + c * p.x - s * p.y, y + s * p.x + c * p.y};
  }
  /// Rotates a direction given in this pose's frame into the parent frame.
  Vec2 rotate(Vec2 v) const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    return {c * v.x - s * v.y, s * v.x + c * v.y};
  }
  /// Maps a point of the parent frame into this pose's frame.
  Vec2 inverse_transform_point(Vec2 p) const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    const double dx = p.x - x, dy = p.y - y;
    return {c * dx + s * dy, -s * dx + c * dy};
  }
  /// X_AC = X_AB * X_BC.
  Pose2 operator*(const Pose2& b) const {
    const Vec2 p = transform_point(b.position());
    return {p.x, p.y, wrap_angle(yaw + b.yaw)};
  }
};

}  // namespace fuselab
