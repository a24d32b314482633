#pragma once
/// \file How a run is going and why it ended (outcome.json): path length, contacts begun, the smallest
/// clearance, the stall and goal tests, and the guards (a non-finite state, a robot tipped over or
/// outside the world's bounds). Simulation::step()'s bookkeeping phase (sim/simulation.h) feeds it
/// every control tick; it knows nothing of Bullet, the robot or the simulation — only what it is handed.
#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "core/bearing_trig.h"
#include "core/pose2.h"
#include "sensors/perception.h"
#include "sim/robot_config.h"
#include "world/world_desc.h"

namespace fuselab {

/// One row of trajectory.csv.
struct TrajectorySample {
  double t_s = 0.0;
  Pose2 X_WR;
  double v_mps = 0.0;        ///< ground-truth forward speed
  double omega_radps = 0.0;  ///< ground-truth turn rate
};

/// Why a run ended. kLeftWorld and kTippedOver end it where the guard found the robot: outside the
/// world's bounds (World::bounds()), or tilted beyond outcome.tip_angle_rad.
enum class EndReason { kRunning, kGoal, kDuration, kStalled, kSourceFinished, kLeftWorld, kTippedOver };
/// outcome.json's `end`: "running", "goal", "duration", "stalled", "source_finished", "left_world", "tipped_over".
const char* end_reason_name(EndReason r);

/// outcome.json.
struct Outcome {
  bool reached_goal = false;
  bool stalled = false;
  Pose2 final_pose;
  double distance_m = 0.0;   ///< path length
  double duration_s = 0.0;
  int collisions = 0;        ///< contacts begun between the robot and anything but the floor
  double min_clearance_m = 0.0;  ///< smallest gap between the robot's footprint and a laser hit
  EndReason end = EndReason::kRunning;  ///< why the run ended (kRunning while it runs)
};

/// A goal disc in the world (unit: m).
struct Goal {
  Vec2 xy_W;
  double radius_m = 0.3;
};

/// The robot after a control period's physics, as the bookkeeping sees it.
struct OutcomeTick {
  double t_s = 0.0;              ///< simulated time now (unit: s)
  Pose2 X_WR;                    ///< ground-truth planar pose of R in W
  double z_m = 0.0;              ///< height of R's origin in W; only checked to be finite (unit: m)
  double up_z = 1.0;             ///< z of R's z axis in W: the cosine of the robot's tilt
  bool touching = false;         ///< in contact with anything but the floor now
  bool source_finished = false;  ///< the command source (a joystick) is finished
};

class OutcomeTracker {
 public:
  /// `footprint_R`: the robot's collision shapes' xy box in R (RobotModel::footprint()); `bounds`:
  /// the world's (World::bounds()), whose xy box the robot must stay in.
  OutcomeTracker(const OutcomeConfig& config, const Eigen::AlignedBox2d& footprint_R, const Aabb& bounds);

  void set_goal(const Goal& goal) { goal_ = goal; }
  const std::optional<Goal>& goal() const { return goal_; }
  /// A stalled robot ends the run (kStalled) instead of only being reported stalled.
  void set_stop_when_stalled(bool on) { stop_when_stalled_ = on; }
  /// The run ends (kDuration) once this much simulated time has passed; none by default (unit: s).
  void set_duration(double seconds) { duration_s_ = seconds; }

  /// A laser scan taken with the robot at X_WR: every hit (a reading short of max_range_m) narrows the
  /// clearance to its distance from the footprint (0 inside it).
  void observe_scan(const LaserScan& scan, const Pose2& X_WR);
  /// The end of a control tick; `trajectory` holds the samples so far, the last one the pose at the
  /// start of this tick. In this order: throws RunError when the pose is not finite; adds the step
  /// from the last sample to the path; counts a contact begun (and clearance 0 while touching); the
  /// stall test (moved less than stall_distance_m from the pose now over the samples of the last
  /// stall_window_s, once that much time has passed); the goal test (sticky). Returns this tick's
  /// verdict — the first of tipped over, left the world, goal, stalled (only when asked to stop),
  /// source finished, duration reached — or kRunning; a verdict becomes end(), kRunning leaves it.
  EndReason observe_tick(const OutcomeTick& tick, const std::vector<TrajectorySample>& trajectory);

  EndReason end() const { return end_; }
  bool reached_goal() const { return reached_goal_; }
  bool stalled() const { return stalled_; }  ///< the stall test's verdict at the last tick
  double distance_m() const { return distance_m_; }
  int collisions() const { return collisions_; }
  /// The smallest clearance so far; none before a laser hit or a contact (unit: m).
  const std::optional<double>& min_clearance_m() const { return min_clearance_m_; }
  /// outcome.json's figures, the robot at `final_pose` after `duration_s`; min_clearance_m is
  /// `no_hit_clearance_m` (the laser's max range) while there is none.
  Outcome outcome(const Pose2& final_pose, double duration_s, double no_hit_clearance_m) const;

 private:
  OutcomeConfig config_;
  Eigen::AlignedBox2d footprint_R_;
  Aabb bounds_;
  std::optional<Goal> goal_;
  bool stop_when_stalled_ = false;
  std::optional<double> duration_s_;  // none: the run has no duration
  EndReason end_ = EndReason::kRunning;
  bool stalled_ = false, reached_goal_ = false;
  double distance_m_ = 0.0;
  int collisions_ = 0;
  bool touching_ = false;
  std::optional<double> min_clearance_m_;
  BearingTrig bearings_;  // the last scan's bearings' cosines and sines
};

}  // namespace fuselab
