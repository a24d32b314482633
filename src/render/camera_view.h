#pragma once
/// \file Where the renderer looks from: a perspective camera at a pose, or an orthographic overhead view.
#include <Eigen/Geometry>
#include <string>

#include "core/angles.h"

namespace fuselab {

/// A camera. Camera frame C (ROS body convention): x forward (the optical axis), y left, z up.
struct CameraView {
  enum class Projection { kPerspective, kOrthographic };
  Projection projection = Projection::kPerspective;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();  ///< camera pose in the world (perspective)
  double hfov_rad = deg_to_rad(45.0);  ///< horizontal field of view, 0 < fov < π (unit: rad)
  int width = 320;                     ///< (unit: pixels)
  int height = 240;                    ///< (unit: pixels)
  double near_m = 0.02;                ///< near clipping distance (unit: m)
  double far_m = 100.0;                ///< far clipping distance (unit: m)
  /// Orthographic overhead: the world rectangle [x_min, x_max] × [y_min, y_max] seen from above, x to the
  /// right of the image and y up; depth from z_top_m down to z_bottom_m.
  double x_min_m = -10, x_max_m = 10, y_min_m = -10, y_max_m = 10;  ///< (unit: m)
  double z_top_m = 50.0, z_bottom_m = -5.0;                         ///< (unit: m)

  /// Throws InputError(what, 0, …) for a size outside 1..4096, a fov outside (0°, 180°), near/far not
  /// 0 < near < far, or an empty overhead rectangle.
  void validate(const std::string& what = "camera") const;

  /// Focal length in pixels, (width/2)/tan(hfov/2) (perspective only) (unit: pixels).
  double focal_px() const;
  /// Vertical field of view for square pixels (unit: rad).
  double vfov_rad() const;
  /// Projects a world point to continuous pixel coordinates (x right, y down, pixel (i, j) covers
  /// [i, i+1) × [j, j+1)); false when it is behind the camera.
  bool project(const Eigen::Vector3d& p_W, Eigen::Vector2d& px) const;

  /// A perspective view.
  static CameraView perspective(const Eigen::Isometry3d& X_WC, double hfov_rad, int width, int height);
  /// An overhead view of the rectangle, `px_per_m` pixels a metre (size derived, checked by validate()).
  static CameraView overhead(double x_min_m, double y_min_m, double x_max_m, double y_max_m, double px_per_m);
};

}  // namespace fuselab
