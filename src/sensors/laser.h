#pragma once
/// \file The planar scanning laser (SICK LMS-200 style) with reflectance.
///
/// One scan: `samples` rays from −fov/2 to +fov/2 (counter-clockwise, 0 straight ahead) in the laser's
/// frame L. Each reads the distance to the nearest collision object in kRayMask (static and dynamic
/// bodies, never the floor or the robot's own links), or max_range_m when it hits nothing. A hit's
/// range gets seeded Gaussian noise (σ = noise_sigma_m), is quantised to range_resolution_m and
/// clamped to [0, max_range_m]; a miss reads max_range_m exactly. Intensity is the hit surface's
/// SurfaceInfo::laser_retro (0 for a miss), hit_model its WorldDesc model index (−1 for a miss).
///
/// While the laser is upright (its z axis within planar_tilt_tolerance_rad of world up) the rays are
/// cast horizontally, at the laser's height, by the exact PlanarRayCaster; when it is tipped further,
/// or with use_bullet_raytest, every ray is a plain btCollisionWorld::rayTest along the laser's true
/// (tilted) directions.
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "core/rng.h"
#include "sensors/perception.h"
#include "sensors/ray_caster.h"
#include "sensors/sensor_config.h"
#include "world/world.h"

namespace fuselab {

class Laser {
 public:
  /// \param seed  seeds the laser's own noise generator
  /// Throws InputError when the config is invalid.
  Laser(World& world, const LaserConfig& config, std::uint64_t seed);

  /// One scan from X_WL (the laser's pose in the world) at simulated time time_s (unit: s).
  /// Reuses out's buffers: no allocation once they are sized.
  void scan(const Eigen::Isometry3d& X_WL, double time_s, LaserScan& out);

  const LaserConfig& config() const { return config_; }
  /// Bearing of reading i in L (unit: rad).
  double bearing_rad(int i) const { return bearing_rad_[static_cast<std::size_t>(i)]; }
  /// Seconds between scans (unit: s).
  double period_s() const { return 1.0 / config_.rate_hz; }
  /// True when the last scan was cast by Bullet rayTest (configured, or the laser was tipped).
  bool last_scan_used_bullet() const { return last_used_bullet_; }
  const PlanarRayCaster& caster() const { return caster_; }

 private:
  World* world_;
  LaserConfig config_;
  Rng rng_;
  PlanarRayCaster caster_;
  std::vector<double> bearing_rad_, cos_b_, sin_b_;
  std::vector<Eigen::Vector2d> dir_W_;
  std::vector<RayHit> hits_;
  bool last_used_bullet_ = false;
};

/// The laser's planar pose in the world: position x, y and the heading of its x axis (unit: m, rad).
Pose2 planar_pose(const Eigen::Isometry3d& X_W);
/// Angle between a frame's z axis and world up (unit: rad).
double tilt_rad(const Eigen::Isometry3d& X_W);

}  // namespace fuselab
