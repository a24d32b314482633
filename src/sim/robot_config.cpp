#include "sim/robot_config.h"

#include <cmath>

#include "core/error.h"
#include "core/files.h"
#include "core/yaml.h"

namespace fuselab {

int PhysicsConfig::substeps() const { return static_cast<int>(std::lround(control_period_s / dt_s)); }

std::string default_robot_config_path() { return (data_dir() / "config" / "pioneer3dx.yaml").string(); }

namespace {

void read_physics(YamlMap& m, PhysicsConfig& p) {
  m.get("dt_s", p.dt_s, 1e-5, 0.1);
  m.get("control_period_s", p.control_period_s, 1e-4, 10.0);
  m.get("gravity_mps2", p.world.gravity_mps2, 0.0, 100.0);
  m.get("solver_iterations", p.world.solver_iterations, 1, 1000);
  m.get("ground_friction", p.world.ground_friction, 0.0, 10.0);
  m.get("global_cfm", p.world.global_cfm, 0.0, 1.0);
  std::string solver = p.world.solver == WorldConfig::Solver::kDantzig ? "dantzig" : "sequential_impulse";
  m.get("solver", solver);
  if (solver == "dantzig") p.world.solver = WorldConfig::Solver::kDantzig;
  else if (solver == "sequential_impulse") p.world.solver = WorldConfig::Solver::kSequentialImpulse;
  else throw m.error("solver", "expected dantzig or sequential_impulse, got '" + solver + "'");
  const double ratio = p.control_period_s / p.dt_s;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio)
    throw m.error("control_period_s", "must be a whole number of physics steps dt_s");
}

void read_build(YamlMap& m, RobotBuildOptions& b, const std::string& file) {
  m.get("friction", b.friction, 0.0, 10.0);
  m.get("wheel_contact_threshold_m", b.wheel_contact_threshold_m, 0.0, 1.0);
  if (YAML::Node k = m.node("kinematic_joints")) {
    if (!k.IsSequence()) throw m.error("kinematic_joints", "expected a list of joint names");
    b.kinematic_joints.clear();
    for (const auto& e : k) {
      if (!e.IsScalar()) throw m.error("kinematic_joints", "expected a list of joint names, got a nested list or map");
      b.kinematic_joints.push_back(e.Scalar());
    }
  }
  for (const char* key : {"link_friction", "joint_armature_kgm2"}) {
    YAML::Node n = m.node(key);
    if (!n) continue;
    if (!n.IsMap()) throw m.error(key, "expected a map of name: value");
    auto& out = std::string(key) == "link_friction" ? b.link_friction : b.joint_armature;
    out.clear();
    YamlMap sub(n, file, m.field(key));
    for (const auto& kv : n) {
      double v = 0.0;
      sub.get(kv.first.Scalar(), v, 0.0, 1e6);
      out.emplace_back(kv.first.Scalar(), v);
    }
    sub.finish();
  }
}

}  // namespace

RobotConfig load_robot_config(const std::string& path) {
  RobotConfig c;
  c.file = path;
  const YAML::Node root = load_yaml_file(path);
  YamlMap m(root, path);
  m.get("urdf", c.urdf);
  {
    YamlMap s(m.node("physics"), path, "physics");
    read_physics(s, c.physics);
    s.finish();
  }
  {
    YamlMap s(m.node("robot"), path, "robot");
    read_build(s, c.build, path);
    s.finish();
  }
  {
    YamlMap s(m.node("drive"), path, "drive");
    c.drive.read(s);
    s.finish();
    c.drive.validate(path);
  }
  {
    YamlMap s(m.node("mounts"), path, "mounts");
    s.get("laser_link", c.mounts.laser_link);
    s.get("sonar_link_prefix", c.mounts.sonar_link_prefix);
    s.get("ptz_pan_joint", c.mounts.ptz_pan_joint);
    s.get("ptz_tilt_joint", c.mounts.ptz_tilt_joint);
    s.get("camera_link", c.mounts.camera_link);
    s.finish();
  }
  c.sensors = SensorsConfig::from_yaml(m.node("sensors"), path, "sensors");
  {
    YamlMap s(m.node("camera"), path, "camera");
    c.camera = PtzConfig::from_yaml(s);
    s.finish();
  }
  {
    YamlMap s(m.node("identification"), path, "identification");
    std::string mode = "laser";
    s.get("mode", mode);
    if (mode != "laser" && mode != "camera") throw s.error("mode", "expected laser or camera, got '" + mode + "'");
    c.identification.camera = mode == "camera";
    s.get("match_radius_m", c.identification.match_radius_m, 1e-3, 10.0);
    YamlMap cam(s.node("camera"), path, "identification.camera");
    c.identification.camera_id = CameraIdConfig::from_yaml(cam);
    cam.finish();
    s.finish();
  }
  c.controller = CommandMappingConfig::from_yaml(m.node("controller"), path, "controller");
  c.controller.validate(path, yaml_line(root));
  c.teleop = TeleopConfig::from_yaml(m.node("teleop"), path, "teleop");
  c.teleop.validate();
  {
    YamlMap s(m.node("outcome"), path, "outcome");
    s.get("stall_window_s", c.outcome.stall_window_s, 0.1, 1e6);
    s.get("stall_distance_m", c.outcome.stall_distance_m, 0.0, 1e3);
    s.get_deg("tip_angle_deg", c.outcome.tip_angle_rad, 1.0, 90.0);
    s.finish();
  }
  m.finish();
  return c;
}

}  // namespace fuselab
