#include "core/error.h"
#include "core/yaml.h"
#include "behaviors/random_behavior.h"

#include <cmath>

#include "core/angles.h"

namespace fuselab {

RandomConfig RandomConfig::from_yaml(const YAML::Node& node, const std::string& file, const std::string& where) {
  RandomConfig c;
  YamlMap m(node, file, where);
  m.get("mean_interval_s", c.mean_interval_s, 0.0, 1e9);
  m.get("full_circle", c.full_circle);
  m.get("magnitude", c.magnitude, 0.0, 1e12);
  m.finish();
  c.validate(file, m.line());
  return c;
}

void RandomConfig::validate(const std::string& file, int line) const {
  // below 1 ms the event loop per call would dominate; nobody wants that rate of change
  if (!(mean_interval_s >= 1e-3) || !std::isfinite(mean_interval_s))
    throw InputError(file, line, "mean_interval_s must be ≥ 0.001 s");
  if (!(magnitude >= 0.0) || !std::isfinite(magnitude)) throw InputError(file, line, "magnitude must be ≥ 0");
}

RandomBehavior::RandomBehavior(const RandomConfig& cfg, std::uint64_t seed) : Behavior("random"), cfg_(cfg) {
  cfg_.validate();
  reset(seed);
}

void RandomBehavior::reset(std::uint64_t seed) {
  seed_ = seed;
  rng_.reseed(seed);
  last_time_s_ = 0.0;
  next_change_s_ = 0.0;
  draw_direction();
  draw_interval();
}

void RandomBehavior::draw_direction() {
  const double half = cfg_.full_circle ? kPi : 0.5 * kPi;
  direction_rad_ = rng_.uniform(-half, half);
}

void RandomBehavior::draw_interval() {
  // exponential inter-arrival times: a Poisson process of rate 1/mean
  next_change_s_ += -cfg_.mean_interval_s * std::log1p(-rng_.uniform());
}

double RandomBehavior::direction_at(double t_s) {
  if (t_s < last_time_s_) reset(seed_);  // back in time: replay from the seed
  last_time_s_ = t_s;
  while (next_change_s_ <= t_s) {
    draw_direction();
    draw_interval();
  }
  return direction_rad_;
}

Vec2 RandomBehavior::compute(const Perception& perception) {
  const double a = direction_at(perception.time_s);
  return Vec2(std::cos(a), std::sin(a)) * cfg_.magnitude;
}

}  // namespace fuselab
