#pragma once
/// \file The joystick command source interface: what the step loop asks for every control tick.
///
/// A source maps the robot's ground-truth drive state to stick positions; the teleop mapping
/// (demo/teleop.h) turns those into (v, ω). Implementations: ScriptedTeacher (a simulated person
/// following a route), TimelineSource (timed stick positions from a CSV file, also used to replay a
/// recorded joystick.csv) and LiveJoystickSource (a Linux joystick device).
#include "core/pose2.h"

namespace fuselab {

/// Stick positions, each in [−1, 1]: forward/back and left/right (left positive).
struct StickAxes {
  double axis_lin = 0.0;  ///< forward positive (unit: dimensionless, [−1, 1])
  double axis_ang = 0.0;  ///< left (counter-clockwise) positive (unit: dimensionless, [−1, 1])
};

/// The robot's ground truth as the step loop hands it to a source at each control tick.
struct DriveState {
  double time_s = 0.0;       ///< simulated time of the tick (unit: s)
  Pose2 X_WR;                ///< pose of the robot frame R in the world W (x_m, y_m, yaw_rad)
  double v_mps = 0.0;        ///< forward body velocity (unit: m/s)
  double omega_radps = 0.0;  ///< yaw rate, counter-clockwise positive (unit: rad/s)
};

/// A source of stick positions, asked once per control tick, in time order.
class JoystickSource {
 public:
  virtual ~JoystickSource();
  /// The stick for this tick, given the robot's state at this tick; axes in [−1, 1].
  virtual StickAxes next(const DriveState& state) = 0;
  /// True once the source has nothing more to say (the step loop may end the run). Default: never.
  virtual bool finished() const { return false; }
};

}  // namespace fuselab
