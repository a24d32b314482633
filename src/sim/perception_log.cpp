#include "sim/perception_log.h"

#include "core/format.h"

namespace fuselab {

void PerceptionLog::append(const Perception& p) {
  const LaserScan& l = p.laser;
  if (csv_.empty()) {
    csv_ = "t_s";
    for (std::size_t i = 0; i < l.size(); ++i) csv_ += ",r" + std::to_string(i);
    for (std::size_t i = 0; i < l.size(); ++i) csv_ += ",i" + std::to_string(i);
    for (std::size_t i = 0; i < p.sonar.range_m.size(); ++i) csv_ += ",s" + std::to_string(i);
    csv_ += ",fiducials\n";
  }
  append_double(csv_, p.time_s);
  for (double r : l.range_m) csv_ += ',', append_double(csv_, r);
  for (double r : l.intensity) csv_ += ',', append_double(csv_, r);
  for (double r : p.sonar.range_m) csv_ += ',', append_double(csv_, r);
  csv_ += ',';
  for (std::size_t k = 0; k < p.fiducials.size(); ++k) {
    const FiducialDetection& f = p.fiducials[k];
    if (k) csv_ += ';';
    csv_ += std::to_string(f.id) + ':';
    append_double(csv_, f.range_m);
    csv_ += ':';
    append_double(csv_, f.bearing_rad);
  }
  csv_ += '\n';
}

nlohmann::json PerceptionLog::geometry(const Perception& p) {
  nlohmann::json j;
  j["laser"] = {{"bearing_rad", p.laser.bearing_rad}, {"max_range_m", p.laser.max_range_m}};
  nlohmann::json mounts = nlohmann::json::array();
  for (const Pose2& m : p.sonar.mount_R) mounts.push_back({m.x, m.y, m.yaw});
  j["sonar"] = {{"mount_R", mounts}, {"max_range_m", p.sonar.max_range_m}};
  return j;
}

}  // namespace fuselab
