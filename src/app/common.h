#pragma once
/// \file What the `fuselab` commands share: argument parsing with `--flag:` errors, loading the
/// world and robot every command takes (--robot, --robot-config, --seed), provenance, outputs.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/pose2.h"
#include "core/process.h"
#include "core/provenance.h"
#include "robot/robot_model.h"
#include "sim/robot_config.h"
#include "sim/outcome_json.h"
#include "sim/simulation.h"
#include "world/world_desc.h"

namespace fuselab::app {

/// The options every world-loading command takes.
struct RobotOptions {
  std::string robot;         ///< --robot URDF (default: the robot config's urdf)
  std::string robot_config;  ///< --robot-config YAML (default: config/pioneer3dx.yaml)
  unsigned long long seed = 1;
  void add_to(CLI::App& cmd);  ///< --robot, --robot-config, --seed and --no-cache
};

/// `--no-cache`: this process and the ones it starts parse every world file (world/world_cache.h).
void add_no_cache_flag(CLI::App& cmd);

/// Loaded inputs and the hash of their bytes (for provenance).
struct Loaded {
  WorldDesc world;
  RobotModel robot;
  RobotConfig config;
  std::vector<std::string> files;  ///< every input file read, for the input hash
};

/// Loads the world SDF, the robot config and the URDF (bad input throws InputError).
Loaded load_inputs(const std::string& world_path, const RobotOptions& opts);
/// Loads only the robot config and URDF.
void load_robot(const RobotOptions& opts, Loaded& out);

/// Parses "a,b,c" into one or more finite numbers; InputError(flag, 0, ...) otherwise.
std::vector<double> parse_number_list(const std::string& text, const std::string& flag);
/// Parses "a,b,c" into exactly `n` finite numbers; InputError(flag, 0, ...) otherwise.
std::vector<double> parse_numbers(const std::string& text, std::size_t n, const std::string& flag, const std::string& form);
/// "X,Y,YAW_DEG" → a pose (yaw converted to radians).
Pose2 parse_pose(const std::string& text, const std::string& flag);



/// The default output folder runs/<command> when --out is not given.
std::string default_out(const std::string& command);

}  // namespace fuselab::app
