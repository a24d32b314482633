#include "behaviors/behavior_factory.h"

#include <algorithm>

#include "behaviors/attract.h"
#include "behaviors/avoid.h"
#include "behaviors/random_behavior.h"
#include "behaviors/sonar_avoid.h"
#include "behaviors/wander.h"
#include "core/yaml.h"

namespace fuselab {

const std::vector<std::string>& known_behavior_names() {
  static const std::vector<std::string> names = {"avoid", "wander", "attract", "sonar_avoid", "random"};
  return names;
}

bool is_known_behavior(const std::string& name) {
  const auto& n = known_behavior_names();
  return std::find(n.begin(), n.end(), name) != n.end();
}

std::unique_ptr<Behavior> make_behavior(const std::string& name, const YAML::Node& cfg, const std::string& file) {
  if (name == "avoid") return std::make_unique<AvoidBehavior>(AvoidConfig::from_yaml(cfg, file, name));
  if (name == "wander") return std::make_unique<WanderBehavior>(WanderConfig::from_yaml(cfg, file, name));
  if (name == "attract") return std::make_unique<AttractBehavior>(AttractConfig::from_yaml(cfg, file, name));
  if (name == "sonar_avoid")
    return std::make_unique<SonarAvoidBehavior>(SonarAvoidConfig::from_yaml(cfg, file, name));
  if (name == "random") return std::make_unique<RandomBehavior>(RandomConfig::from_yaml(cfg, file, name));
  std::string known;
  for (const auto& n : known_behavior_names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError(file, cfg ? yaml_line(cfg) : 0, "unknown behavior '" + name + "' (known: " + known + ")");
}

}  // namespace fuselab
