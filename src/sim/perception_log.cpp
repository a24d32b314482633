#include "sim/perception_log.h"

#include "core/format.h"

namespace fuselab {

void PerceptionLog::append(const Perception& p) {
  const LaserScan& l = p.laser;
  if (!csv_) {
    std::vector<std::string> header{"t_s"};
    for (std::size_t i = 0; i < l.size(); ++i) header.push_back("r" + std::to_string(i));
    for (std::size_t i = 0; i < l.size(); ++i) header.push_back("i" + std::to_string(i));
    for (std::size_t i = 0; i < p.sonar.range_m.size(); ++i) header.push_back("s" + std::to_string(i));
    header.push_back("fiducials");
    csv_.emplace(header);
  }
  csv_->cell(p.time_s);
  for (double r : l.range_m) csv_->cell(r);
  for (double r : l.intensity) csv_->cell(r);
  for (double r : p.sonar.range_m) csv_->cell(r);
  std::string fiducials;  // id:range_m:bearing_rad;…
  for (std::size_t k = 0; k < p.fiducials.size(); ++k) {
    const FiducialDetection& f = p.fiducials[k];
    if (k) fiducials += ';';
    fiducials += std::to_string(f.id) + ':';
    append_double(fiducials, f.range_m);
    fiducials += ':';
    append_double(fiducials, f.bearing_rad);
  }
  csv_->text(fiducials);
  csv_->end_row();
}

const std::string& PerceptionLog::csv() const {
  static const std::string none;
  return csv_ ? csv_->str() : none;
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
