#pragma once
/// \file `sonar_avoid`: the avoid field over the sonar ring (paper §5.1, distinct from `avoid`
/// because the sensor differs). Every transducer with range d < horizon gives a vector at its
/// heading in R + 180° of magnitude gain·(horizon/d − 1); the behavior's vector is their sum.
#include <string>

#include <yaml-cpp/yaml.h>

#include "behaviors/avoid.h"

namespace fuselab {

/// Settings of `sonar_avoid`: the same fields and defaults as `avoid` (horizon 2 m, gain 1,
/// min_range_m 0.01, normalize off: when on, the sum is divided by the number of transducers).
struct SonarAvoidConfig : AvoidConfig {
  /// Reads horizon_m, gain, min_range_m, normalize (strict).
  static SonarAvoidConfig from_yaml(const YAML::Node& node, const std::string& file,
                                    const std::string& where = "sonar_avoid");
};

/// Sonar obstacle avoidance.
class SonarAvoidBehavior : public Behavior {
 public:
  explicit SonarAvoidBehavior(const SonarAvoidConfig& cfg = {});
  /// The repulsive field of the latest sonar ranges, each at its transducer's heading (mount_R yaw).
  Vec2 compute(const Perception& perception) override;
  bool reads_sonar() const override { return true; }
  const SonarAvoidConfig& config() const { return cfg_; }

 private:
  SonarAvoidConfig cfg_;
  std::vector<double> heading_rad_;  // scratch, reused between calls
  BearingTrig headings_;             // their cosines and sines
};

}  // namespace fuselab
