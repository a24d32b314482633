#include "bench/bench_inputs.h"

#include <fstream>

#include "core/files.h"
#include "world/sdf_loader.h"

namespace fuselab::bench {
namespace {

// A /proc/self/status field in kB, as MB (0 when absent).
double proc_status_mb(const std::string& key) {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind(key + ":", 0) == 0) return std::stod(line.substr(key.size() + 1)) / 1024.0;
  return 0.0;
}

}  // namespace

DefaultRobot load_default_robot() {
  DefaultRobot r;
  r.config = load_robot_config(default_robot_config_path());
  r.model = load_urdf(resolve_data_path(r.config.urdf).string());
  return r;
}

WorldDesc load_data_world(const std::string& file_name) { return load_sdf_world((data_dir() / "worlds" / file_name).string()); }

double peak_memory_mb() { return proc_status_mb("VmHWM"); }

}  // namespace fuselab::bench
