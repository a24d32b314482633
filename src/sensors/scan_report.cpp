#include "sensors/scan_report.h"

#include <cstdio>

#include "core/angles.h"
#include "core/format.h"

namespace fuselab {

nlohmann::json scan_json(const LaserScan& laser, const std::vector<FiducialDetection>& fiducials, const SonarScan& sonar) {
  nlohmann::json j;
  j["laser"]["origin"] = {{"x_m", laser.origin_W.x}, {"y_m", laser.origin_W.y}, {"yaw_rad", laser.origin_W.yaw}};
  j["laser"]["bearing_rad"] = laser.bearing_rad;
  j["laser"]["range_m"] = laser.range_m;
  j["laser"]["intensity"] = laser.intensity;
  j["fiducials"] = nlohmann::json::array();
  for (const auto& f : fiducials) j["fiducials"].push_back({{"id", f.id}, {"range_m", f.range_m}, {"bearing_rad", f.bearing_rad}});
  j["sonar"] = nlohmann::json::array();
  for (std::size_t i = 0; i < sonar.range_m.size(); ++i)
    j["sonar"].push_back({{"index", static_cast<int>(i)}, {"range_m", sonar.range_m[i]}});
  return j;
}

std::string scan_table(const LaserScan& laser, const std::vector<FiducialDetection>& fiducials, const SonarScan& sonar) {
  std::string s;
  char buf[160];
  std::snprintf(buf, sizeof buf, "laser at x %.3f m, y %.3f m, yaw %.2f deg; %zu readings, max %.3f m\n", laser.origin_W.x,
                laser.origin_W.y, rad_to_deg(laser.origin_W.yaw), laser.size(), laser.max_range_m);
  s += buf;
  s += "  index  bearing_deg  range_m  intensity  model\n";
  for (std::size_t i = 0; i < laser.size(); ++i) {
    std::snprintf(buf, sizeof buf, "  %5zu  %11.2f  %7.3f  %9.2f  %5d\n", i, rad_to_deg(laser.bearing_rad[i]), laser.range_m[i],
                  laser.intensity[i], i < laser.hit_model.size() ? laser.hit_model[i] : -1);
    s += buf;
  }
  std::snprintf(buf, sizeof buf, "fiducials: %zu\n", fiducials.size());
  s += buf;
  if (!fiducials.empty()) s += "     id  range_m  bearing_deg  width_m\n";
  for (const auto& f : fiducials) {
    std::snprintf(buf, sizeof buf, "  %5d  %7.3f  %11.2f  %7.3f\n", f.id, f.range_m, rad_to_deg(f.bearing_rad), f.width_m);
    s += buf;
  }
  std::snprintf(buf, sizeof buf, "sonar: %zu transducers, max %.3f m\n", sonar.range_m.size(), sonar.max_range_m);
  s += buf;
  if (!sonar.range_m.empty()) s += "  index  range_m\n";
  for (std::size_t i = 0; i < sonar.range_m.size(); ++i) {
    std::snprintf(buf, sizeof buf, "  %5zu  %7.3f\n", i, sonar.range_m[i]);
    s += buf;
  }
  return s;
}

}  // namespace fuselab
