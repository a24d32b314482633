#pragma once
/// \file The scripted teacher: a simulated person who drives a route with the joystick.
///
/// Per control tick, in this order:
///   1. perceive  push the true state into a ring buffer; the teacher acts on the state of
///                `delay_s` ago (a whole number of control periods). Until that much time has
///                passed it has seen nothing and holds the stick centred.
///   2. track     follow the current route segment's line with a carrot `lookahead_m` ahead of the
///                robot's projection on it; move to the next segment once the robot has passed the
///                segment's end. Lines, not chords: in a narrow corridor the robot stays on the
///                centre line and turns at the corner, it does not cut it.
///   3. speed     cruise speed, capped by a braking profile towards the next corner (the sharper the
///                corner, the slower the arrival, reached `brake_margin_m` before it) and towards the
///                last waypoint (half the arrival radius before it); the speed falls with
///                the heading error (squared), and beyond `turn_in_place_deg` the teacher turns in
///                place; the speed rises at most at `accel_mps2`.
///   4. turn      ω = turn_gain · heading error, limited to max_turn_rate.
///   5. stick     (v, ω) → axes by the inverse teleop mapping, plus Ornstein–Uhlenbeck stick noise
///                per axis (σ in stick units, time constant τ), clamped to [−1, 1].
///   6. stop      within the arrival radius of the last waypoint the teacher lets go of the stick
///                (exactly centred, no noise) for good; finished() once the robot is also seen stopped.
/// Everything random comes from the seed: the noise, and a per-seed jitter of the style's cruise speed
/// (`style_jitter`), so three seeds give three slightly different demonstrations.
#include <cstdint>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "core/angles.h"
#include "core/rng.h"
#include "demo/joystick_source.h"
#include "demo/route.h"
#include "demo/teleop.h"

namespace fuselab {

/// How one teacher likes to drive (what differs between people).
struct TeacherStyle {
  double cruise_speed_mps = 0.4;                   ///< preferred speed on straight lines (unit: m/s)
  double lookahead_m = 0.6;                        ///< carrot distance along the segment's line (unit: m)
  double turn_gain_per_s = 2.0;                    ///< ω per radian of heading error (unit: 1/s)
  double max_turn_rate_radps = deg_to_rad(90.0);   ///< fastest turn the teacher asks for (unit: rad/s); YAML max_turn_rate_deg_s
  double turn_in_place_rad = deg_to_rad(45.0);     ///< beyond this heading error: v = 0, turn in place (unit: rad); YAML turn_in_place_deg
  double accel_mps2 = 0.5;                         ///< how fast the teacher pushes the stick up (unit: m/s²)
  double brake_mps2 = 0.25;                        ///< comfortable braking towards corners and the goal (unit: m/s²)
  double creep_speed_mps = 0.05;                   ///< slowest forward speed while approaching a sharp corner or the goal (unit: m/s)
  double brake_margin_m = 0.15;                    ///< be down to the corner speed this far before a corner, to cover the reaction delay (unit: m)

  /// Reads the fields above (angles in degrees) from a YAML map; strict.
  static TeacherStyle from_yaml(const YAML::Node& node, const std::string& file, const std::string& where = "style");
  /// Throws InputError naming the field for a value out of range.
  void validate() const;
};

/// The human-like parts that every teacher shares, and the style.
struct TeacherConfig {
  double delay_s = 0.2;          ///< reaction delay: the stick acts on the state seen this long ago (unit: s)
  double noise_lin_sigma = 0.02; ///< stationary std of the stick noise on axis_lin (unit: stick, [0, 1]); 0 = off
  double noise_ang_sigma = 0.02; ///< stationary std of the stick noise on axis_ang (unit: stick, [0, 1]); 0 = off
  double noise_tau_s = 0.5;      ///< time constant of the Ornstein–Uhlenbeck stick noise (unit: s)
  double style_jitter = 0.05;    ///< per-seed relative jitter of the cruise speed, uniform in ±this (unit: fraction)
  double stop_speed_mps = 0.02;  ///< the robot counts as stopped below this speed (unit: m/s)
  double stop_omega_radps = deg_to_rad(3.0);  ///< … and below this yaw rate (unit: rad/s); YAML stop_omega_deg_s
  TeacherStyle style;            ///< YAML map `style`

  /// Reads the fields above from a YAML map (null: defaults); strict: unknown keys are errors.
  static TeacherConfig from_yaml(const YAML::Node& node, const std::string& file, const std::string& where = "teacher");
  /// Throws InputError naming the field for a value out of range.
  void validate() const;
};

/// A simulated person following a Route with the joystick. Deterministic: the same route, config,
/// teleop scales, control period, seed and state sequence give the same axes bit for bit.
class ScriptedTeacher : public JoystickSource {
 public:
  /// \param control_period_s the step loop's control period: next() is called once per period (unit: s)
  /// \param seed             seeds the stick noise and the style jitter
  /// Throws InputError when the config is out of range or the style asks for more than the teleop
  /// scales allow (cruise speed > v_max, max turn rate > ω_max).
  ScriptedTeacher(Route route, TeacherConfig cfg, TeleopConfig teleop, double control_period_s, std::uint64_t seed);

  StickAxes next(const DriveState& state) override;
  /// True once the robot has been seen within the arrival radius of the last waypoint and stopped.
  bool finished() const override;

  /// The reaction delay in control ticks: round(delay_s / control_period_s).
  int delay_ticks() const { return delay_ticks_; }
  /// The style after this seed's jitter.
  const TeacherStyle& style() const { return style_; }
  /// The polyline being followed (the robot's first seen position prepended when it did not start at
  /// the first waypoint); empty before the teacher has seen anything.
  const std::vector<Vec2>& polyline_W() const { return points_; }
  /// Index of the segment being followed (into polyline_W()).
  std::size_t segment() const { return segment_; }
  /// True once the teacher has let go of the stick at the goal.
  bool arrived() const { return arrived_; }

 private:
  StickAxes intent(const DriveState& seen);
  void start(const DriveState& seen);

  Route route_;
  TeacherConfig cfg_;
  TeacherStyle style_;
  TeleopConfig teleop_;
  double period_s_;
  int delay_ticks_;

  std::vector<DriveState> buffer_;  // ring buffer of the last delay_ticks_ + 1 states
  std::size_t head_ = 0;            // where the next state goes
  long long ticks_ = 0;             // states received so far

  Rng noise_lin_rng_;
  Rng noise_ang_rng_;
  double noise_lin_ = 0.0, noise_ang_ = 0.0;  // OU states (unit: stick)

  bool started_ = false;
  bool arrived_ = false;
  bool stopped_ = false;
  std::vector<Vec2> points_;
  std::size_t segment_ = 0;
  double v_intent_mps_ = 0.0;  // last commanded forward speed (for the acceleration limit)
};

}  // namespace fuselab
