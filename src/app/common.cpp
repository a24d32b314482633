#include "app/common.h"

#include <sstream>

#include "core/angles.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/files.h"
#include "core/format.h"
#include "core/hash.h"
#include "world/sdf_loader.h"
#include "world/world_cache.h"

namespace fuselab::app {

void RobotOptions::add_to(CLI::App& cmd) {
  cmd.add_option("--robot", robot, "robot URDF (default: the robot config's urdf)");
  cmd.add_option("--robot-config", robot_config, "robot config YAML (default: config/pioneer3dx.yaml)");
  cmd.add_option("--seed", seed, "seed of every random number in the run (default 1)")->check(CLI::NonNegativeNumber);
  add_no_cache_flag(cmd);
}

void add_no_cache_flag(CLI::App& cmd) {
  cmd.add_flag_callback("--no-cache", [] { disable_world_cache(); },
                        "parse every SDF world, neither reading nor writing the world cache (docs/formats.md)");
}

void load_robot(const RobotOptions& opts, Loaded& out) {
  const std::string cfg_path = opts.robot_config.empty() ? default_robot_config_path() : opts.robot_config;
  out.config = load_robot_config(cfg_path);
  out.files.push_back(cfg_path);
  const std::string urdf = opts.robot.empty() ? resolve_data_path(out.config.urdf).string() : opts.robot;
  out.robot = load_urdf(urdf);
  out.files.push_back(urdf);
}

Loaded load_inputs(const std::string& world_path, const RobotOptions& opts) {
  Loaded l;
  l.world = load_sdf_world(world_path);
  l.files.push_back(world_path);
  load_robot(opts, l);
  return l;
}

std::vector<double> parse_numbers(const std::string& text, std::size_t n, const std::string& flag, const std::string& form) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    double v;
    if (!parse_double(item, v)) throw InputError(flag, 0, "'" + item + "' is not a finite number (expected " + form + ")");
    out.push_back(v);
  }
  if (!text.empty() && text.back() == ',') out.push_back(0), out.push_back(0);  // trailing comma: wrong count below
  if (out.size() != n) throw InputError(flag, 0, "expected " + form + ", got '" + text + "'");
  return out;
}

Pose2 parse_pose(const std::string& text, const std::string& flag) {
  const auto v = parse_numbers(text, 3, flag, "X,Y,YAW_DEG");
  return Pose2{v[0], v[1], wrap_angle(deg_to_rad(v[2]))};
}

std::string default_out(const std::string& command) { return "runs/" + command; }

std::vector<double> parse_number_list(const std::string& text, const std::string& flag) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    double v;
    if (!parse_double(item, v)) throw InputError(flag, 0, "'" + item + "' is not a finite number");
    out.push_back(v);
  }
  if (out.empty()) throw InputError(flag, 0, "expected a comma-separated list of numbers");
  return out;
}


}  // namespace fuselab::app
