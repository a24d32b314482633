#pragma once
/// \file One learning record: what the behaviors predicted and what the teacher commanded, per
/// control tick. Learning works on these plain values, not on perception.
#include <optional>
#include <vector>

#include "core/vec2.h"

namespace fuselab {

/// One control tick of a demonstration.
struct Record {
  double t_s = 0.0;              ///< simulated time (unit: s)
  double cmd_v_mps = 0.0;        ///< commanded forward speed (unit: m/s)
  double cmd_omega_radps = 0.0;  ///< commanded turn rate (unit: rad/s)
  /// Angle θ in R of the vector the command expresses (the command mapping's inverse), nullopt where
  /// it cannot tell (v = 0: turning in place or stopped) (unit: rad).
  std::optional<double> cmd_angle_rad;
  /// Each behavior's vector in R, in the experiment's order; the first is the reference (weight 1).
  std::vector<Vec2> vectors_R;
};

}  // namespace fuselab
