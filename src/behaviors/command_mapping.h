#pragma once
/// \file The command mapping (fused vector f → (v, ω)) and its inverse ((v, ω) → the angle θ of the
/// vector that would have produced it), exactly as docs/architecture.md writes them. One object holds the
/// constants, so that the controller and the learner read commands the same way.
///
///   θ = atan2(f_y, f_x);  |f| < ε: stop (v = 0, ω = 0)
///   |θ| ≤ 45°:        v = v_fwd,  ω = k·θ
///   45° < |θ| < 135°: v = 0,      ω = sign(θ)·ω_turn
///   |θ| ≥ 135°:       v = −v_rev, ω = k·(θ − sign(θ)·π)      (the robot backs along f)
///
///   inverse: v > 0 → θ = ω/k;  v < 0 → θ = ω/k − sign(ω)·π (π when ω = 0);  v = 0 → cannot tell.
#include <optional>
#include <string>

#include <yaml-cpp/yaml.h>

#include "core/vec2.h"

namespace fuselab {

/// A motion command for the base: forward speed and turn rate of R.
struct Command {
  double v_mps = 0.0;        ///< forward speed along R's x (unit: m/s)
  double omega_radps = 0.0;  ///< turn rate, counter-clockwise positive (unit: rad/s)
};

/// Constants of the command mapping. The paper gives none; these suit a Pioneer 3-DX in the paper's
/// corridors: 0.3 m/s forward is a quarter of the 1.2 m/s top speed, slow enough for the 2 m avoid
/// horizon to act over more than 6 s of travel at a 10 Hz control rate (3 cm a tick); reversing is
/// slower (0.15 m/s) because the laser sees only the front half; k = 1 rad/s per rad and
/// ω_turn = 45°/s make ω continuous at the ±45° zone boundary (k·45° = ω_turn), so the controller does
/// not chatter there. ω is capped at the Pioneer's 300°/s; validate() insists that the map itself never
/// reaches the cap, so that inverse(map(f)) recovers θ.
struct CommandMappingConfig {
  double v_fwd_mps = 0.3;                      ///< forward speed in the front zone (unit: m/s)
  double v_rev_mps = 0.15;                     ///< reverse speed in the rear zone (unit: m/s)
  double omega_turn_radps = 0.7853981633974483;  ///< turn-in-place rate in the side zones, 45°/s (unit: rad/s)
  double k_omega = 1.0;                        ///< gain k from angle to turn rate (unit: rad/s per rad)
  double epsilon = 1e-9;                       ///< |f| below this stops the robot (unit: as f)
  double omega_max_radps = 5.235987755982989;  ///< cap on |ω|, the Pioneer's 300°/s (unit: rad/s)

  /// Reads v_fwd_mps, v_rev_mps, omega_turn_deg_s, k_omega, epsilon, omega_max_deg_s (strict).
  static CommandMappingConfig from_yaml(const YAML::Node& node, const std::string& file,
                                        const std::string& where = "command_mapping");
  /// Throws InputError(file, line, ...): speeds and k must be > 0, ε ≥ 0, ω_turn ≤ ω_max and
  /// k·45° ≤ ω_max (the front and rear zones never saturate).
  void validate(const std::string& file = "", int line = 0) const;
};

/// The fused vector → command map and its inverse.
class CommandMapping {
 public:
  explicit CommandMapping(const CommandMappingConfig& cfg = {});
  /// The command for the fused vector f_R. Zones are decided on the components (front: f_x ≥ |f_y|,
  /// rear: −f_x ≥ |f_y|), which is |θ| ≤ 45° and |θ| ≥ 135° without rounding at the boundaries.
  Command map(Vec2 f_R) const;
  /// The angle θ in R (unit: rad, in [−π, π] up to rounding) that (v, ω) expresses, from ω and the
  /// sign of v only; nullopt when v = 0 (turning in place or stopped: cannot tell).
  std::optional<double> inverse(double v_mps, double omega_radps) const;
  /// Same, for a command.
  std::optional<double> inverse(const Command& c) const { return inverse(c.v_mps, c.omega_radps); }
  const CommandMappingConfig& config() const { return cfg_; }

 private:
  double cap(double omega) const;
  CommandMappingConfig cfg_;
};

}  // namespace fuselab
