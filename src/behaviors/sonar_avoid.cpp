#include "behaviors/sonar_avoid.h"

#include <cassert>

namespace fuselab {

SonarAvoidConfig SonarAvoidConfig::from_yaml(const YAML::Node& node, const std::string& file, const std::string& where) {
  SonarAvoidConfig c;
  static_cast<AvoidConfig&>(c) = AvoidConfig::from_yaml(node, file, where);
  return c;
}

SonarAvoidBehavior::SonarAvoidBehavior(const SonarAvoidConfig& cfg) : Behavior("sonar_avoid"), cfg_(cfg) {
  cfg_.validate();
}

Vec2 SonarAvoidBehavior::compute(const Perception& perception) {
  const SonarScan& sonar = perception.sonar;
  assert(sonar.mount_R.size() == sonar.range_m.size());
  heading_rad_.resize(sonar.mount_R.size());
  for (std::size_t i = 0; i < sonar.mount_R.size(); ++i) heading_rad_[i] = sonar.mount_R[i].yaw;
  headings_.update(heading_rad_);
  return repulsive_field(headings_, sonar.range_m, cfg_);
}

}  // namespace fuselab
