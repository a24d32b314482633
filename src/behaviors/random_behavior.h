#pragma once
/// \file `random`: random direction change (paper §5.1). A vector of constant magnitude whose
/// direction jumps at the events of a seeded Poisson process in simulated time; each new direction is
/// uniform in the front half (|θ| ≤ 90°) or the full circle. The vector is a function of
/// perception.time_s and the seed only: the events are laid out from t = 0, so calling at any set of
/// times gives the same answers (going back in time replays from the seed).
#include <cstdint>
#include <string>

#include <yaml-cpp/yaml.h>

#include "behaviors/behavior.h"
#include "core/rng.h"

namespace fuselab {

/// Settings of `random`. The paper gives no numbers; these are a gentle default.
struct RandomConfig {
  /// Mean time between direction changes (unit: s).
  double mean_interval_s = 2.0;
  /// New directions from the full circle instead of the front half.
  bool full_circle = false;
  /// Magnitude of the vector (unit: dimensionless).
  double magnitude = 1.0;

  /// Reads mean_interval_s, full_circle, magnitude (strict).
  static RandomConfig from_yaml(const YAML::Node& node, const std::string& file, const std::string& where = "random");
  /// Throws InputError(file, line, ...) naming the bad field.
  void validate(const std::string& file = "", int line = 0) const;
};

/// Random direction changes at a seeded Poisson rate.
class RandomBehavior : public Behavior {
 public:
  explicit RandomBehavior(const RandomConfig& cfg = {}, std::uint64_t seed = 1);
  /// The current random direction at perception.time_s, times the magnitude.
  Vec2 compute(const Perception& perception) override;
  /// Restarts the process from `seed` (the first direction is drawn at t = 0).
  void reset(std::uint64_t seed) override;
  /// The direction in R at time t_s (unit: rad); advances (or replays) the process.
  double direction_at(double t_s);
  const RandomConfig& config() const { return cfg_; }

 private:
  void draw_direction();
  void draw_interval();

  RandomConfig cfg_;
  std::uint64_t seed_ = 1;
  Rng rng_;
  double direction_rad_ = 0.0;
  double next_change_s_ = 0.0;  // time of the next event
  double last_time_s_ = 0.0;    // latest time asked for
};

}  // namespace fuselab
