#pragma once
/// \file The teleop mapping, stick → command: v = axis_lin · v_max, ω = axis_ang · ω_max (docs/architecture.md).
///
/// Defaults are the Pioneer 3-DX's spec-sheet top speeds, 1.2 m/s and 300 °/s (docs/robot.md): a stick at
/// full deflection asks the robot for everything it can do, as ARIA's joystick drive does, so a
/// recorded joystick.csv means the same thing on every setup. A careful person indoors uses a
/// fraction of that range; so does the scripted teacher (cruise 0.4 m/s ≈ axis 0.33, turns up to
/// 90 °/s = axis 0.3), which keeps stick noise small in command units and leaves headroom.
#include <string>

#include <yaml-cpp/yaml.h>

#include "core/angles.h"
#include "demo/joystick_source.h"

namespace fuselab {

/// Scales of the teleop mapping.
struct TeleopConfig {
  double v_max_mps = 1.2;                      ///< forward speed at axis_lin = 1 (unit: m/s); YAML v_max_mps
  double omega_max_radps = deg_to_rad(300.0);  ///< yaw rate at axis_ang = 1 (unit: rad/s); YAML omega_max_deg_s

  /// Reads `v_max_mps`, `omega_max_deg_s` from a YAML map (null: defaults); unknown keys are errors.
  static TeleopConfig from_yaml(const YAML::Node& node, const std::string& file, const std::string& where = "teleop");
  /// Throws InputError naming the field when a value is out of range (both scales must be > 0).
  void validate() const;
};

/// A drive command (v, ω) produced by the teleop mapping.
struct TeleopCommand {
  double v_mps = 0.0;        ///< forward speed (unit: m/s)
  double omega_radps = 0.0;  ///< yaw rate, counter-clockwise positive (unit: rad/s)
};

/// v = axis_lin · v_max, ω = axis_ang · ω_max. Axes outside [−1, 1] are clamped to it.
TeleopCommand teleop_command(const StickAxes& axes, const TeleopConfig& cfg);
/// The inverse: the stick that asks for (v, ω), each axis clamped to [−1, 1].
StickAxes stick_for_command(double v_mps, double omega_radps, const TeleopConfig& cfg);
/// Clamps a value into [−1, 1] (NaN becomes 0: a stick cannot report NaN; −0 becomes +0).
double clamp_axis(double a);

}  // namespace fuselab
