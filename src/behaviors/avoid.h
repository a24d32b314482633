#pragma once
/// \file `avoid`: laser obstacle avoidance (paper §5.1). Every reading with d < horizon (2 m) gives a
/// vector at bearing + 180° of magnitude gain·(horizon/d − 1); the behavior's vector is their sum.
/// Readings at exactly the horizon count as free (docs/architecture.md).
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "behaviors/behavior.h"
#include "core/bearing_trig.h"

namespace fuselab {

/// Settings of `avoid` (and, through SonarAvoidConfig, of `sonar_avoid`).
struct AvoidConfig {
  /// Obstacles nearer than this repel; the paper's 2 m (unit: m).
  double horizon_m = 2.0;
  /// Scale of every reading's magnitude horizon/d − 1; the paper's 1 (unit: dimensionless).
  double gain = 1.0;
  /// Ranges below this are taken as this, so that a 0 m reading (a sensor fault, or touching) gives a
  /// large but finite push: 2/0.01 − 1 = 199 (unit: m). The paper is silent; the LMS-200 cannot
  /// measure closer than a few centimetres anyway.
  double min_range_m = 0.01;
  /// Divide the sum by the number of readings (all readings of the scan), so that weights learned with
  /// 181, 361 or 721 readings compare. Off in the paper.
  bool normalize = false;

  /// Reads the keys horizon_m, gain, min_range_m, normalize (strict: unknown keys are errors).
  static AvoidConfig from_yaml(const YAML::Node& node, const std::string& file, const std::string& where = "avoid");
  /// Throws InputError(file, line, ...) naming the bad field.
  void validate(const std::string& file = "", int line = 0) const;
};

/// The repulsive field over a set of rays, shared by `avoid` and `sonar_avoid`: Σ over rays with
/// range_m[i] < horizon of gain·(horizon/max(d, min_range) − 1) at heading i + π, divided by the
/// number of rays when cfg.normalize. Non-finite ranges are skipped (and not counted). `heading`
/// holds the rays' headings' cosines and sines (BearingTrig::update with their headings first).
Vec2 repulsive_field(const BearingTrig& heading, const std::vector<double>& range_m, const AvoidConfig& cfg);

/// Laser obstacle avoidance.
class AvoidBehavior : public Behavior {
 public:
  explicit AvoidBehavior(const AvoidConfig& cfg = {});
  /// The repulsive field of the latest laser scan (zero before the first scan).
  Vec2 compute(const Perception& perception) override;
  const AvoidConfig& config() const { return cfg_; }

 private:
  AvoidConfig cfg_;
  BearingTrig bearings_;  // the scan's bearings' cosines and sines
};

}  // namespace fuselab
