#include "core/error.h"
#include "core/yaml.h"
#include "behaviors/avoid.h"

#include <cassert>
#include <cmath>


namespace fuselab {

AvoidConfig AvoidConfig::from_yaml(const YAML::Node& node, const std::string& file, const std::string& where) {
  AvoidConfig c;
  YamlMap m(node, file, where);
  m.get("horizon_m", c.horizon_m, 0.0, 1e6);
  m.get("gain", c.gain, 0.0, 1e12);
  m.get("min_range_m", c.min_range_m, 0.0, 1e6);
  m.get("normalize", c.normalize);
  m.finish();
  c.validate(file, m.line());
  return c;
}

void AvoidConfig::validate(const std::string& file, int line) const {
  if (!(horizon_m > 0.0) || !std::isfinite(horizon_m)) throw InputError(file, line, "horizon_m must be > 0");
  if (!(gain >= 0.0) || !std::isfinite(gain)) throw InputError(file, line, "gain must be ≥ 0");
  if (!(min_range_m > 0.0) || !(min_range_m < horizon_m))
    throw InputError(file, line, "min_range_m must be in (0, horizon_m)");
}

Vec2 repulsive_field(const BearingTrig& heading, const std::vector<double>& range_m, const AvoidConfig& cfg) {
  assert(heading.size() == range_m.size());
  Vec2 sum;
  std::size_t counted = 0;
  for (std::size_t i = 0; i < range_m.size(); ++i) {
    const double d = range_m[i];
    if (!std::isfinite(d)) continue;
    ++counted;
    if (!(d < cfg.horizon_m)) continue;  // at or beyond the horizon: free
    const double magnitude = cfg.gain * (cfg.horizon_m / std::max(d, cfg.min_range_m) - 1.0);
    // bearing + 180°: away from the obstacle
    sum += Vec2(-heading.cos(i), -heading.sin(i)) * magnitude;
  }
  if (cfg.normalize && counted > 0) sum = sum / static_cast<double>(counted);
  return sum;
}

AvoidBehavior::AvoidBehavior(const AvoidConfig& cfg) : Behavior("avoid"), cfg_(cfg) { cfg_.validate(); }

Vec2 AvoidBehavior::compute(const Perception& perception) {
  const LaserScan& scan = perception.laser;
  bearings_.update(scan.bearing_rad);
  return repulsive_field(bearings_, scan.range_m, cfg_);
}

}  // namespace fuselab
