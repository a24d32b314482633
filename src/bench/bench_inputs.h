#pragma once
/// \file What every measurement of `fuselab bench` takes (docs/performance.md): the world, the robot
/// and its config as loaded, and the seed; and the loaders the micro-benchmarks (bench/) and the
/// tests share.
#include <cstdint>
#include <string>

#include "robot/robot_model.h"
#include "sim/robot_config.h"
#include "world/world_desc.h"

namespace fuselab::bench {

/// The loaded inputs of a benchmark (owned by the caller, who keeps them alive while it measures).
struct BenchInputs {
  const WorldDesc& world;
  const RobotModel& robot;
  const RobotConfig& config;
  std::uint64_t seed = 1;
};

/// The default robot: config/pioneer3dx.yaml and the URDF it names.
struct DefaultRobot {
  RobotConfig config;
  RobotModel model;
};
DefaultRobot load_default_robot();

/// A world of the data folder, e.g. "scenario1.sdf" (worlds/scenario1.sdf).
WorldDesc load_data_world(const std::string& file_name);

/// This process's peak resident memory so far (VmHWM of /proc/self/status), in MB; 0 when unknown.
double peak_memory_mb();

}  // namespace fuselab::bench
