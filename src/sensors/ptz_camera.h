#pragma once
/// \file The pan-tilt-zoom camera's state and limits (Canon VC-C4, docs/robot.md), pure logic: commands
/// set targets, update(dt) moves pan, tilt and zoom towards them at the rated speeds, never faster.
/// Pan is counter-clockwise positive (left), tilt positive up; zoom is a factor F ≥ 1 with horizontal
/// field of view 2·atan(tan(22.5°)/F).
#include <Eigen/Geometry>
#include <string>

#include "core/angles.h"
#include "core/yaml.h"

namespace fuselab {

/// PTZ limits, speeds and image format. Degrees in YAML (`*_deg` keys), radians here.
struct PtzConfig {
  double pan_min_rad = deg_to_rad(-98.0);      ///< (unit: rad) Player canonvcc4 / ARIA ArVCC4
  double pan_max_rad = deg_to_rad(98.0);       ///< (unit: rad)
  double tilt_min_rad = deg_to_rad(-30.0);     ///< (unit: rad)
  double tilt_max_rad = deg_to_rad(88.0);      ///< (unit: rad)
  double pan_speed_radps = deg_to_rad(90.0);   ///< maximum pan rate (unit: rad/s)
  double tilt_speed_radps = deg_to_rad(69.0);  ///< maximum tilt rate (unit: rad/s)
  double wide_hfov_rad = deg_to_rad(45.0);     ///< horizontal field of view at F = 1 (unit: rad)
  /// Largest zoom factor: tan(22.5°)/tan(0.985°) ≈ 24.09, the F at which the formula gives docs/robot.md's
  /// 1.97° at full zoom (the often quoted "F ≈ 22.8" is the ratio 45/1.97, which the formula maps to 2.08°).
  double zoom_max = 24.09;
  double zoom_rate_per_s = 10.0;               ///< zoom factor change per second, at most (unit: 1/s)
  double initial_zoom = 1.0;                   ///< zoom factor at start, 1..zoom_max
  int width = 320;                             ///< image width (unit: pixels), 1..4096
  int height = 240;                            ///< image height (unit: pixels), 1..4096
  double frame_rate_hz = 10.0;                 ///< frames per second (unit: Hz)

  /// Throws InputError(file, 0, …) for inconsistent limits, speeds ≤ 0, a zoom below 1 (0 included) or
  /// above zoom_max, an image size outside 1..4096 or a frame rate ≤ 0.
  void validate(const std::string& file = "ptz") const;
  /// Reads keys pan_min_deg, pan_max_deg, tilt_min_deg, tilt_max_deg, pan_speed_degps, tilt_speed_degps,
  /// wide_hfov_deg, zoom_max, zoom_rate_per_s, initial_zoom, width, height, frame_rate_hz (all optional,
  /// unknown keys are errors), then validates (errors at the offending line).
  static PtzConfig from_yaml(YamlMap& map);
};

/// Where the PTZ head sits on the robot (from the URDF): the pan joint's origin in R and the tilt
/// joint's origin in the pan link, both at zero angles; the camera frame is the tilt link frame
/// (x along the optical axis, y left, z up).
struct PtzMount {
  Eigen::Isometry3d X_RP = Eigen::Isometry3d::Identity();  ///< pan joint frame in the robot frame R
  Eigen::Isometry3d X_PT = Eigen::Isometry3d::Identity();  ///< tilt joint frame in the pan link
};

class PtzCamera {
 public:
  /// Validates `config` (InputError) and starts at pan 0, tilt 0, zoom initial_zoom.
  explicit PtzCamera(const PtzConfig& config = {});

  /// Target pan, clamped to the limits as the real head does (unit: rad).
  void set_target_pan(double pan_rad);
  /// Target tilt, clamped to the limits (unit: rad).
  void set_target_tilt(double tilt_rad);
  /// Target zoom factor; throws InputError("zoom", …) below 1 (0 included), above zoom_max, or not finite.
  void set_target_zoom(double zoom);
  /// Target zoom given as the horizontal field of view, clamped to the reachable range (unit: rad).
  void set_target_hfov(double hfov_rad);
  /// Moves pan, tilt and zoom towards their targets over dt, each at most at its rated speed
  /// (unit: s; dt < 0 is an invariant violation).
  void update(double dt_s);
  /// Jumps to the targets at once (for `fuselab render --pan/--tilt/--zoom`, not for simulation).
  void snap_to_targets();

  double pan_rad() const { return pan_rad_; }    ///< current pan (unit: rad)
  double tilt_rad() const { return tilt_rad_; }  ///< current tilt (unit: rad)
  double zoom() const { return zoom_; }          ///< current zoom factor
  double target_pan_rad() const { return target_pan_rad_; }
  double target_tilt_rad() const { return target_tilt_rad_; }
  double target_zoom() const { return target_zoom_; }
  /// True when pan, tilt and zoom have reached their targets.
  bool at_target() const;

  /// Horizontal field of view at zoom F: 2·atan(tan(wide/2)/F) (unit: rad).
  double hfov_rad() const { return hfov_for_zoom(zoom_); }
  double hfov_for_zoom(double zoom) const;
  /// The zoom factor giving horizontal field of view `hfov_rad` (not clamped).
  double zoom_for_hfov(double hfov_rad) const;
  /// Vertical field of view for square pixels (unit: rad).
  double vfov_rad() const;

  /// The camera's pose in R through the mount: X_RC = X_RP · Rz(pan) · X_PT · Ry(−tilt)
  /// (tilt up raises the optical axis x towards z).
  Eigen::Isometry3d X_RC(const PtzMount& mount) const;
  /// The camera's pose in R when the caller has posed the tilt link already (URDF joint poses at the
  /// current angles): the tilt link frame is the camera frame.
  static Eigen::Isometry3d X_RC_from_tilt_link(const Eigen::Isometry3d& X_R_tilt_link) { return X_R_tilt_link; }

  const PtzConfig& config() const { return config_; }
  /// Seconds between frames (unit: s).
  double frame_period_s() const { return 1.0 / config_.frame_rate_hz; }

 private:
  PtzConfig config_;
  double pan_rad_ = 0.0, tilt_rad_ = 0.0, zoom_ = 1.0;
  double target_pan_rad_ = 0.0, target_tilt_rad_ = 0.0, target_zoom_ = 1.0;
};

}  // namespace fuselab
