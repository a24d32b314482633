#pragma once
/// \file Value snapshots of what the robot's sensors report, the input of every behavior.
/// Sensors fill them at their own rates; the step loop hands the latest ones to the behaviors.
#include <vector>

#include "core/pose2.h"

namespace fuselab {

/// One laser scan. Bearings are as the laser measures them: 0 straight ahead, counter-clockwise
/// positive; the laser is mounted aligned with the robot frame R, so they are bearings in R too.
struct LaserScan {
  double time_s = -1.0;           ///< simulated time of the scan (unit: s); < 0 before the first scan
  Pose2 origin_W;                 ///< the laser's planar pose in the world at the scan (x_m, y_m, yaw_rad)
  double max_range_m = 8.0;       ///< a ray that hits nothing reads this (unit: m)
  std::vector<double> bearing_rad;  ///< (unit: rad)
  std::vector<double> range_m;      ///< (unit: m) noisy, quantised, clamped to [0, max_range_m]
  std::vector<double> intensity;    ///< surface reflectance: the hit surface's <laser_retro>, 0 for none
  std::vector<int> hit_model;       ///< WorldDesc model index of the hit, -1 for none (ground truth, for tests and the finder)
  std::size_t size() const { return range_m.size(); }
};

/// A fiducial found in a laser scan: contiguous bright readings.
struct FiducialDetection {
  int id = -1;               ///< the fiducial's id; -1 while unidentified (camera mode)
  double range_m = 0.0;      ///< mean range of its bright readings (to its surface) (unit: m)
  double bearing_rad = 0.0;  ///< middle of its bright readings, in R (unit: rad)
  double width_m = 0.0;      ///< chord between the first and last bright reading (unit: m)
  int first_reading = 0;     ///< index of the first bright reading in the scan
  int last_reading = 0;      ///< index of the last bright reading
  bool id_from_camera = false;  ///< true when the id was decoded from a camera image
};

/// The sonar ring's latest ranges.
struct SonarScan {
  double time_s = -1.0;             ///< (unit: s)
  double max_range_m = 5.0;         ///< no echo reads this (unit: m)
  std::vector<Pose2> mount_R;       ///< each transducer's pose in R (position and heading)
  std::vector<double> range_m;      ///< one per transducer (unit: m)
};

/// Everything a behavior may look at in one control tick.
struct Perception {
  double time_s = 0.0;                       ///< (unit: s)
  LaserScan laser;
  std::vector<FiducialDetection> fiducials;
  SonarScan sonar;
  Pose2 odometry;                            ///< wheel-odometry pose estimate in the odometry frame
  double odom_v_mps = 0.0;                   ///< (unit: m/s)
  double odom_omega_radps = 0.0;             ///< (unit: rad/s)
};

}  // namespace fuselab
