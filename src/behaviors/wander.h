#pragma once
/// \file `wander`: attraction to unoccupied space (paper §5.1). Every laser reading in the front
/// 180° (|bearing| ≤ 90°) with d ≥ horizon (2 m) gives a vector of magnitude 1 at its bearing; the
/// behavior's vector is their sum. Readings at exactly the horizon count as free (docs/architecture.md).
#include <string>

#include <yaml-cpp/yaml.h>

#include "behaviors/behavior.h"
#include "core/bearing_trig.h"

namespace fuselab {

/// Settings of `wander`.
struct WanderConfig {
  /// A reading at or beyond this is free space; the paper's 2 m (unit: m).
  double horizon_m = 2.0;
  /// Magnitude of every free reading's vector; the paper's 1 (unit: dimensionless).
  double magnitude = 1.0;
  /// Half the field of view that counts: |bearing| ≤ this; the paper's front 180° (unit: rad; YAML
  /// `half_fov_deg`, default 90).
  double half_fov_rad = 1.5707963267948966;
  /// Divide the sum by the number of readings inside the field of view, so that weights learned with
  /// 181, 361 or 721 readings compare. Off in the paper.
  bool normalize = false;

  /// Reads horizon_m, magnitude, half_fov_deg, normalize (strict).
  static WanderConfig from_yaml(const YAML::Node& node, const std::string& file, const std::string& where = "wander");
  /// Throws InputError(file, line, ...) naming the bad field.
  void validate(const std::string& file = "", int line = 0) const;
};

/// Attraction to free space in front.
class WanderBehavior : public Behavior {
 public:
  explicit WanderBehavior(const WanderConfig& cfg = {});
  /// Sum of unit vectors towards free readings of the latest scan (zero before the first scan).
  Vec2 compute(const Perception& perception) override;
  const WanderConfig& config() const { return cfg_; }

 private:
  WanderConfig cfg_;
  BearingTrig bearings_;  // the scan's bearings' cosines and sines
};

}  // namespace fuselab
