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
  Vec2 transform_point(Vec2 p) const;
  /// Rotates a direction given in this pose's frame into the parent frame.
  Vec2 rotate(Vec2 v) const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    return {c * v.x - s * v.y, s * v.x + c * v.y};
  }
  /// Maps a point of the parent frame into this pose's frame.
  Vec2 inverse_transform_point(Vec2 p) const;
  /// X_AC = X_AB * X_BC.
  Pose2 operator*(const Pose2& b) const {
    const Vec2 p = transform_point(b.position());
    return {p.x, p.y, wrap_angle(yaw + b.yaw)};
  }
};

/// A pose with its yaw's cosine and sine taken once, for mapping many points: the very arithmetic of
/// Pose2's own transform_point and inverse_transform_point, so the very same bits.
struct Pose2Trig {
  explicit Pose2Trig(const Pose2& p) : x(p.x), y(p.y), c(std::cos(p.yaw)), s(std::sin(p.yaw)) {}
  Vec2 transform_point(Vec2 p) const { return {x + c * p.x - s * p.y, y + s * p.x + c * p.y}; }
  Vec2 inverse_transform_point(Vec2 p) const {
    const double dx = p.x - x, dy = p.y - y;
    return {c * dx + s * dy, -s * dx + c * dy};
  }
  double x, y, c, s;
};

inline Vec2 Pose2::transform_point(Vec2 p) const { return Pose2Trig(*this).transform_point(p); }
inline Vec2 Pose2::inverse_transform_point(Vec2 p) const { return Pose2Trig(*this).inverse_transform_point(p); }

}  // namespace fuselab
