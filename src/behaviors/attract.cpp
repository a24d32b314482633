#include "core/error.h"
#include "core/yaml.h"
#include "behaviors/attract.h"

#include <algorithm>
#include <cmath>


namespace fuselab {

AttractConfig AttractConfig::from_yaml(const YAML::Node& node, const std::string& file, const std::string& where) {
  AttractConfig c;
  YamlMap m(node, file, where);
  std::vector<double> ids;
  m.get("goal_ids", ids);
  for (double v : ids) {
    if (v != std::floor(v) || v < 0.0 || v > 63.0)
      throw m.error("goal_ids", "ids must be whole numbers from 0 to 63");
    c.goal_ids.push_back(static_cast<int>(v));
  }
  m.get("magnitude", c.magnitude, 0.0, 1e12);
  m.finish();
  c.validate(file, m.line());
  return c;
}

void AttractConfig::validate(const std::string& file, int line) const {
  if (!(magnitude >= 0.0) || !std::isfinite(magnitude)) throw InputError(file, line, "magnitude must be ≥ 0");
  for (int id : goal_ids)
    if (id < 0 || id > 63) throw InputError(file, line, "goal_ids must be from 0 to 63");
}

bool AttractConfig::is_goal(int id) const {
  if (id < 0) return false;
  return goal_ids.empty() || std::find(goal_ids.begin(), goal_ids.end(), id) != goal_ids.end();
}

AttractBehavior::AttractBehavior(const AttractConfig& cfg) : Behavior("attract"), cfg_(cfg) { cfg_.validate(); }

Vec2 AttractBehavior::compute(const Perception& perception) {
  Vec2 sum;
  for (const FiducialDetection& f : perception.fiducials)
    if (cfg_.is_goal(f.id)) sum += Vec2(std::cos(f.bearing_rad), std::sin(f.bearing_rad)) * cfg_.magnitude;
  return sum;
}

}  // namespace fuselab
