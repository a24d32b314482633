#include "sensors/sensor_config.h"

#include "core/error.h"
#include "core/yaml.h"

namespace fuselab {

namespace {
// YamlMap::get on an absent key currently throws ("expected a single value": YamlMap::node returns a
// default-constructed, hence defined, YAML::Node), so only present keys are read; absent ones keep
// their defaults. finish() still rejects unknown keys.
template <typename T, typename... Bounds>
void opt(YamlMap& m, const std::string& key, T& out, Bounds... bounds) {
  if (m.has(key)) m.get(key, out, bounds...);
}

void require(bool ok, const std::string& file, int line, const std::string& msg) {
  if (!ok) throw InputError(file, line, msg);
}
}  // namespace

void LaserConfig::validate(const std::string& file, int line) const {
  require(samples >= 1, file, line, "laser: samples must be at least 1, got " + std::to_string(samples));
  require(fov_rad > 0.0 && fov_rad <= 2.0 * kPi + 1e-12, file, line, "laser: fov must be in (0, 360] degrees");
  require(max_range_m > 0.0, file, line, "laser: max_range_m must be > 0");
  require(range_resolution_m >= 0.0, file, line, "laser: range_resolution_m must be ≥ 0");
  require(noise_sigma_m >= 0.0, file, line, "laser: noise_sigma_m must be ≥ 0");
  require(rate_hz > 0.0, file, line, "laser: rate_hz must be > 0");
  require(planar_tilt_tolerance_rad >= 0.0, file, line, "laser: planar_tilt_tolerance must be ≥ 0");
}

LaserConfig LaserConfig::from_yaml(const YAML::Node& node, const std::string& file, const std::string& where) {
  LaserConfig c;
  YamlMap m(node, file, where);
  opt(m, "samples", c.samples, 1);
  m.get_deg("fov_deg", c.fov_rad, 1e-9, 360.0);
  opt(m, "max_range_m", c.max_range_m, 1e-9);
  opt(m, "range_resolution_m", c.range_resolution_m, 0.0);
  opt(m, "noise_sigma_m", c.noise_sigma_m, 0.0);
  opt(m, "rate_hz", c.rate_hz, 1e-9);
  opt(m, "bright_threshold", c.bright_threshold);
  opt(m, "use_bullet_raytest", c.use_bullet_raytest);
  m.get_deg("planar_tilt_tolerance_deg", c.planar_tilt_tolerance_rad);
  m.finish();
  c.validate(file, m.line());
  return c;
}

void FiducialConfig::validate(const std::string& file, int line) const {
  require(max_range_m > 0.0, file, line, "fiducial: max_range_m must be > 0");
  require(min_readings >= 1, file, line, "fiducial: min_readings must be at least 1");
  require(los_margin_m >= 0.0, file, line, "fiducial: los_margin_m must be ≥ 0");
}

FiducialConfig FiducialConfig::from_yaml(const YAML::Node& node, const std::string& file, const std::string& where) {
  FiducialConfig c;
  YamlMap m(node, file, where);
  opt(m, "max_range_m", c.max_range_m);
  opt(m, "bright_threshold", c.bright_threshold);
  opt(m, "min_readings", c.min_readings, 1);
  opt(m, "los_margin_m", c.los_margin_m);
  m.finish();
  c.validate(file, m.line());
  return c;
}

void SonarConfig::validate(const std::string& file, int line) const {
  require(transducers >= 1, file, line, "sonar: transducers must be at least 1");
  require(cone_rad >= 0.0 && cone_rad < kPi, file, line, "sonar: cone must be in [0, 180) degrees");
  require(rays_per_cone >= 1, file, line, "sonar: rays_per_cone must be at least 1");
  require(min_range_m >= 0.0, file, line, "sonar: min_range_m must be ≥ 0");
  require(max_range_m > min_range_m, file, line, "sonar: max_range_m must be > min_range_m");
  require(rate_hz > 0.0, file, line, "sonar: rate_hz must be > 0");
  require(noise_sigma_m >= 0.0, file, line, "sonar: noise_sigma_m must be ≥ 0");
  require(critical_angle_rad > 0.0 && critical_angle_rad <= kPi / 2, file, line,
          "sonar: critical_angle must be in (0, 90] degrees");
  require(planar_tilt_tolerance_rad >= 0.0, file, line, "sonar: planar_tilt_tolerance must be ≥ 0");
}

SonarConfig SonarConfig::from_yaml(const YAML::Node& node, const std::string& file, const std::string& where) {
  SonarConfig c;
  YamlMap m(node, file, where);
  opt(m, "transducers", c.transducers, 1);
  m.get_deg("cone_deg", c.cone_rad);
  opt(m, "rays_per_cone", c.rays_per_cone, 1);
  opt(m, "min_range_m", c.min_range_m);
  opt(m, "max_range_m", c.max_range_m);
  opt(m, "rate_hz", c.rate_hz, 1e-9);
  opt(m, "noise_sigma_m", c.noise_sigma_m, 0.0);
  m.get_deg("critical_angle_deg", c.critical_angle_rad);
  m.get_deg("planar_tilt_tolerance_deg", c.planar_tilt_tolerance_rad);
  m.finish();
  c.validate(file, m.line());
  return c;
}

SensorsConfig SensorsConfig::from_yaml(const YAML::Node& node, const std::string& file, const std::string& where) {
  SensorsConfig c;
  YamlMap m(node, file, where);
  const std::string prefix = where.empty() ? "" : where + ".";
  if (m.has("laser")) c.laser = LaserConfig::from_yaml(m.node("laser"), file, prefix + "laser");
  else m.node("laser");
  if (m.has("fiducial")) c.fiducial = FiducialConfig::from_yaml(m.node("fiducial"), file, prefix + "fiducial");
  else m.node("fiducial");
  if (m.has("sonar")) c.sonar = SonarConfig::from_yaml(m.node("sonar"), file, prefix + "sonar");
  else m.node("sonar");
  m.finish();
  return c;
}

}  // namespace fuselab
