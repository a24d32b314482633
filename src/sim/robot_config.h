#pragma once
/// \file The robot's configuration (config/pioneer3dx.yaml): physics step, how the URDF is built,
/// the drive, the sensors and their mounts, the camera, the controller's command mapping, the teleop
/// scales and how outcomes are judged. Every section maps 1:1 onto a component's config struct.
#include <string>
#include <utility>
#include <vector>

#include "behaviors/command_mapping.h"
#include "demo/teleop.h"
#include "robot/diff_drive.h"
#include "robot/robot.h"
#include "sensors/camera_id.h"
#include "sensors/ptz_camera.h"
#include "sensors/sensor_config.h"
#include "world/world.h"

namespace fuselab {

/// The fixed-step schedule. The physics step is a model parameter: at 1/30 s (with the world's
/// constraint force mixing) the drive tests (tests/robot/drive_test.cpp) give the figures of 0.01 s
/// within their tolerances, with three steps a control period instead of ten (docs/robot.md); the
/// control period is the laser's 10 Hz.
struct PhysicsConfig {
  double dt_s = 1.0 / 30.0;         ///< physics step (unit: s); three to a control period
  double control_period_s = 0.1;    ///< one Simulation::step() (unit: s); a whole number of dt
  WorldConfig world;                ///< solver and ground
  int substeps() const;             ///< control_period_s / dt_s
};

/// Names of the URDF frames the sensors ride on.
struct MountConfig {
  std::string laser_link = "laser";
  std::string sonar_link_prefix = "sonar_";  ///< sonar_0 … sonar_{N−1}
  std::string ptz_pan_joint = "ptz_pan_joint";
  std::string ptz_tilt_joint = "ptz_tilt_joint";
  std::string camera_link = "camera";  ///< the optical frame: x along the axis, y left, z up
};

/// How outcomes are judged (docs/experiments.md: stalled = moved less than 5 cm in the last 5 s).
struct OutcomeConfig {
  double stall_window_s = 5.0;     ///< (unit: s)
  double stall_distance_m = 0.05;  ///< (unit: m)
  double tip_angle_rad = 0.7853981633974483;  ///< the run fails when the robot tilts more than this (45°)
};

/// How fiducial ids are known (issue: Player's laservisualbarcode). `laser`: the world's id of the
/// beacon the laser's bright patch lies on. `camera`: an id only once the PTZ camera has turned and
/// zoomed onto the patch and read its colour bands from a rendered image; until then the detection
/// has id −1 (attract ignores it). Identified beacons are remembered by their position.
struct IdentificationConfig {
  bool camera = false;           ///< YAML mode: laser | camera
  double match_radius_m = 0.3;   ///< a detection within this of an identified beacon takes its id (unit: m)
  CameraIdConfig camera_id;      ///< YAML camera: {...}
};

struct RobotConfig {
  std::string file;  ///< the YAML it came from
  std::string urdf = "models/pioneer3dx/pioneer3dx.urdf";  ///< resolved through data_dir() when relative
  PhysicsConfig physics;
  RobotBuildOptions build;
  DiffDriveConfig drive;
  MountConfig mounts;
  SensorsConfig sensors;
  PtzConfig camera;
  IdentificationConfig identification;
  CommandMappingConfig controller;
  TeleopConfig teleop;
  OutcomeConfig outcome;
};

/// Reads a robot config (strict: unknown keys, wrong types and out-of-range values are errors with
/// file, line and field). A missing section keeps its defaults.
RobotConfig load_robot_config(const std::string& path);
/// The default robot config: data_dir()/config/pioneer3dx.yaml.
std::string default_robot_config_path();

}  // namespace fuselab
