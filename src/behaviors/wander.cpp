#include "core/error.h"
#include "core/yaml.h"
#include "behaviors/wander.h"

#include <cassert>
#include <cmath>

#include "core/angles.h"

namespace fuselab {

WanderConfig WanderConfig::from_yaml(const YAML::Node& node, const std::string& file, const std::string& where) {
  WanderConfig c;
  YamlMap m(node, file, where);
  m.get("horizon_m", c.horizon_m, 0.0, 1e6);
  m.get("magnitude", c.magnitude, 0.0, 1e12);
  m.get_deg("half_fov_deg", c.half_fov_rad, 0.0, 180.0);
  m.get("normalize", c.normalize);
  m.finish();
  c.validate(file, m.line());
  return c;
}

void WanderConfig::validate(const std::string& file, int line) const {
  if (!(horizon_m > 0.0) || !std::isfinite(horizon_m)) throw InputError(file, line, "horizon_m must be > 0");
  if (!(magnitude >= 0.0) || !std::isfinite(magnitude)) throw InputError(file, line, "magnitude must be ≥ 0");
  if (!(half_fov_rad > 0.0) || half_fov_rad > kPi) throw InputError(file, line, "half_fov_deg must be in (0, 180]");
}

WanderBehavior::WanderBehavior(const WanderConfig& cfg) : Behavior("wander"), cfg_(cfg) { cfg_.validate(); }

Vec2 WanderBehavior::compute(const Perception& perception) {
  const LaserScan& scan = perception.laser;
  assert(scan.bearing_rad.size() == scan.range_m.size());
  bearings_.update(scan.bearing_rad);
  Vec2 sum;
  std::size_t in_view = 0;
  for (std::size_t i = 0; i < scan.range_m.size(); ++i) {
    const double b = scan.bearing_rad[i];
    if (!(std::abs(b) <= cfg_.half_fov_rad)) continue;
    if (!std::isfinite(scan.range_m[i])) continue;
    ++in_view;
    if (scan.range_m[i] >= cfg_.horizon_m) sum += Vec2(bearings_.cos(i), bearings_.sin(i)) * cfg_.magnitude;
  }
  if (cfg_.normalize && in_view > 0) sum = sum / static_cast<double>(in_view);
  return sum;
}

}  // namespace fuselab
