#pragma once
/// \file What the `fuselab` commands share: argument parsing with `--flag:` errors, loading the
/// world and robot every command takes (--robot, --robot-config, --seed), provenance, outputs.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/pose2.h"
#include "robot/robot_model.h"
#include "sim/robot_config.h"
#include "sim/simulation.h"
#include "world/world_desc.h"

namespace fuselab::app {

/// The options every world-loading command takes.
struct RobotOptions {
  std::string robot;         ///< --robot URDF (default: the robot config's urdf)
  std::string robot_config;  ///< --robot-config YAML (default: config/pioneer3dx.yaml)
  unsigned long long seed = 1;
  void add_to(CLI::App& cmd);
};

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

/// The provenance object of every JSON output: version, commit, seed, hash of the inputs' bytes
/// and of the arguments.
nlohmann::json provenance(const std::vector<std::string>& files, std::uint64_t seed, const std::string& command_line);
/// The command line as typed (for provenance).
std::string& command_line();

/// Writes JSON (2-space indent, trailing newline) atomically.
void write_json(const std::string& path, const nlohmann::json& j);
/// trajectory.csv text.
std::string trajectory_csv(const std::vector<TrajectorySample>& t);

/// The default output folder runs/<command> when --out is not given.
std::string default_out(const std::string& command);

/// A worker process failed; it has printed its own one-line message: exit with its code.
struct WorkerFailed {
  int code;
};

/// Worker processes that a signal to this process must also stop (SIGINT/SIGTERM are passed on).
void add_worker(int pid);
void clear_workers();
/// This process is a worker: on a signal it removes its temporaries and exits silently.
void set_worker_process();

/// Marks where a run is, for the message printed on SIGINT/SIGTERM.
void set_stage(const char* stage);

}  // namespace fuselab::app
