#pragma once
/// \file Finds fiducials in a laser scan, as Player/Stage's laser-based finders did.
///
/// A *patch* is a run of contiguous bright readings (intensity ≥ bright_threshold) on one model: a
/// run is split where hit_model changes, so two fiducials side by side are two patches. A patch on a
/// model that is a fiducial (SurfaceInfo::fiducial_id ≥ 0) becomes a FiducialDetection when it has at
/// least min_readings readings, its mean range is within max_range_m and the line of sight to the
/// beacon is clear: a ray from the laser towards the patch's middle, traced only as far as the
/// beacon's surface (less los_margin_m) — not to max range, which was Stage's bug (a beacon with a
/// wall right behind it was missed). Bright patches on surfaces that are not fiducials get no id;
/// they are reported apart (bright_patches) for the camera mode, which reads ids from the image.
#include <vector>

#include "sensors/perception.h"
#include "sensors/ray_caster.h"
#include "sensors/sensor_config.h"
#include "world/world.h"

namespace fuselab {

/// A run of contiguous bright readings on one model.
struct BrightPatch {
  int model_index = -1;      ///< WorldDesc model index of the bright surface
  int fiducial_id = -1;      ///< the model's fiducial id, -1 when it is not a fiducial
  int first_reading = 0;     ///< index of the first bright reading in the scan
  int last_reading = 0;      ///< index of the last bright reading
  double range_m = 0.0;      ///< mean range of its readings (unit: m)
  double bearing_rad = 0.0;  ///< middle of its first and last bearings, in the laser frame (unit: rad)
  double width_m = 0.0;      ///< chord between the first and last reading's points (unit: m)
  int readings() const { return last_reading - first_reading + 1; }
};

/// Every bright patch of a scan, fiducial or not, in scan order (no range or line-of-sight test).
std::vector<BrightPatch> all_bright_patches(const LaserScan& scan, double bright_threshold);

class FiducialFinder {
 public:
  /// Throws InputError when the config is invalid.
  FiducialFinder(World& world, const FiducialConfig& config);

  /// Detections of fiducials in `scan` (cast from X_WL, needed for the line-of-sight ray), in scan order.
  /// \param bright_patches  if given, receives the bright patches on non-fiducial surfaces (no id)
  void find(const LaserScan& scan, const Eigen::Isometry3d& X_WL, std::vector<FiducialDetection>& out,
            std::vector<BrightPatch>* bright_patches = nullptr);

  /// True when nothing but the beacon itself lies on the ray from X_WL's origin at bearing_rad (in L)
  /// up to range_m − los_margin_m.
  bool line_of_sight(const Eigen::Isometry3d& X_WL, double bearing_rad, double range_m, int beacon_model);

  const FiducialConfig& config() const { return config_; }

 private:
  World* world_;
  FiducialConfig config_;
  PlanarRayCaster caster_;
  std::vector<BrightPatch> patches_;
  std::vector<Eigen::Vector2d> dir_;
  std::vector<RayHit> hit_;
};

}  // namespace fuselab
