#pragma once
/// \file Configuration of the laser, the fiducial finder and the sonar ring: one struct per
/// component with defaults, filled 1:1 from YAML (strict: an unknown key is an error) and validated
/// once at load, every error naming the file, the line and the field.
#include <cstdint>
#include <string>

#include <yaml-cpp/yaml.h>

#include "core/angles.h"

namespace fuselab {

/// SICK LMS-200 style planar laser (docs/robot.md). Degrees only in YAML (`fov_deg`), radians here.
struct LaserConfig {
  int samples = 181;                 ///< readings per scan (181, 361, 721 for 1°, 0.5°, 0.25° over 180°)
  double fov_rad = kPi;              ///< field of view, first to last reading (unit: rad); YAML `fov_deg`
  double max_range_m = 8.0;          ///< a ray that hits nothing reads this (unit: m); LMS modes 8.191 and 81.91
  double range_resolution_m = 0.001; ///< ranges are quantised to this step (unit: m); 0 = no quantisation
  /// Gaussian range noise, 1σ (unit: m); 0 turns noise off. Source: SICK "LMS 200/211/220/221/291 Laser
  /// Measurement Systems, Technical Description" (2006), technical data: statistical error typ. 5 mm (1σ)
  /// in mm mode for ranges up to 8 m (systematic error ±15 mm is not modelled).
  double noise_sigma_m = 0.005;
  double rate_hz = 10.0;             ///< scans per second (unit: Hz); the LMS-200 does 75 Hz at best
  double bright_threshold = 1.0;     ///< a reading is bright when intensity ≥ this (docs/architecture.md)
  /// Plain per-ray btCollisionWorld::rayTest instead of the planar caster (for benchmarks and checks).
  bool use_bullet_raytest = false;
  /// The planar caster is used while the laser's z axis is within this of world up (unit: rad); beyond,
  /// the whole scan is cast with Bullet along the tilted rays. Within it, rays are cast horizontally
  /// (a laser on a level mount): the Pioneer pitches by a few tenths of a degree when it accelerates,
  /// and at 0.002 rad 37 % of a run's scans went to Bullet's slower and less exact ray test (measured,
  /// fuselab bench); at 1° a ray's height at 8 m moves by 14 cm and its range by 1.2 mm.
  double planar_tilt_tolerance_rad = 0.017453292519943295;

  /// Throws InputError for zero samples, fov ≤ 0 or > 360°, range ≤ 0, negative σ, resolution < 0, rate ≤ 0.
  void validate(const std::string& file = "", int line = 0) const;
  /// Reads the keys samples, fov_deg, max_range_m, range_resolution_m, noise_sigma_m, rate_hz,
  /// bright_threshold, use_bullet_raytest, planar_tilt_tolerance_deg, then validates.
  static LaserConfig from_yaml(const YAML::Node& node, const std::string& file, const std::string& where = "laser");
};

/// Finds fiducials (runs of bright readings) in a laser scan.
struct FiducialConfig {
  double max_range_m = 8.0;       ///< fiducials farther than this are not reported (unit: m); the paper used 8 m
  double bright_threshold = 1.0;  ///< a reading is bright when intensity ≥ this
  int min_readings = 1;           ///< a detection needs at least this many bright readings
  /// The line-of-sight check stops this short of the beacon's surface (unit: m).
  double los_margin_m = 0.02;

  void validate(const std::string& file = "", int line = 0) const;
  /// Keys: max_range_m, bright_threshold, min_readings, los_margin_m.
  static FiducialConfig from_yaml(const YAML::Node& node, const std::string& file, const std::string& where = "fiducial");
};

/// Pioneer sonar ring (Polaroid transducers), modelled as a planar fan of rays per transducer.
struct SonarConfig {
  int transducers = 16;                     ///< number of transducers (the ring's poses are given at each scan)
  double cone_rad = deg_to_rad(30.0);       ///< full cone width (unit: rad), Stage's Pioneer model; YAML `cone_deg`
  int rays_per_cone = 5;                    ///< rays spread evenly over the cone (1 = the axis only)
  double min_range_m = 0.1;                 ///< (unit: m) Stage's Pioneer model
  double max_range_m = 5.0;                 ///< no echo reads this (unit: m) Stage's Pioneer model; ARIA says 4.335
  /// Ring cycles per second (unit: Hz). A default, not a measured figure: the Pioneer fires its
  /// transducers one after another, so a full ring takes longer than one ping.
  double rate_hz = 10.0;
  /// Range noise, 1σ (unit: m). A default, not from a data sheet; 0 turns noise off.
  double noise_sigma_m = 0.01;
  /// A ray meeting a surface at more than this from its normal is reflected away: no echo (unit: rad).
  /// YAML `critical_angle_deg`. 60° is a default, not a measured figure.
  double critical_angle_rad = deg_to_rad(60.0);
  /// See LaserConfig::planar_tilt_tolerance_rad (unit: rad).
  double planar_tilt_tolerance_rad = 0.017453292519943295;

  void validate(const std::string& file = "", int line = 0) const;
  /// Keys: transducers, cone_deg, rays_per_cone, min_range_m, max_range_m, rate_hz, noise_sigma_m,
  /// critical_angle_deg, planar_tilt_tolerance_deg.
  static SonarConfig from_yaml(const YAML::Node& node, const std::string& file, const std::string& where = "sonar");
};

/// All three, as the `sensors:` section of a robot config (keys laser, fiducial, sonar).
struct SensorsConfig {
  LaserConfig laser;
  FiducialConfig fiducial;
  SonarConfig sonar;
  static SensorsConfig from_yaml(const YAML::Node& node, const std::string& file, const std::string& where = "sensors");
};

}  // namespace fuselab
