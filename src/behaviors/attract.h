#pragma once
/// \file `attract`: attraction to goal objects (paper §5.1). Every detected goal fiducial gives a
/// vector of magnitude 1 at its bearing; the behavior's vector is their sum.
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "behaviors/behavior.h"

namespace fuselab {

/// Settings of `attract`.
struct AttractConfig {
  /// Fiducial ids that are goals; empty means any identified fiducial (id ≥ 0). Unidentified
  /// detections (id −1) never attract.
  std::vector<int> goal_ids;
  /// Magnitude of every goal's vector; the paper's 1 (unit: dimensionless).
  double magnitude = 1.0;

  /// Reads goal_ids (a list of whole numbers 0–63) and magnitude (strict).
  static AttractConfig from_yaml(const YAML::Node& node, const std::string& file, const std::string& where = "attract");
  /// Throws InputError(file, line, ...) naming the bad field.
  void validate(const std::string& file = "", int line = 0) const;
  /// True when a fiducial with this id is a goal.
  bool is_goal(int id) const;
};

/// Attraction to the goal fiducials in view.
class AttractBehavior : public Behavior {
 public:
  explicit AttractBehavior(const AttractConfig& cfg = {});
  /// Sum of unit vectors at the bearings of the goal fiducials detected (zero when none).
  Vec2 compute(const Perception& perception) override;
  const AttractConfig& config() const { return cfg_; }

 private:
  AttractConfig cfg_;
};

}  // namespace fuselab
