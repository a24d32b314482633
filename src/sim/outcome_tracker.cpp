#include "sim/outcome_tracker.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/format.h"
#include "sim/sim_time.h"

namespace fuselab {

const char* end_reason_name(EndReason r) {
  switch (r) {
    case EndReason::kRunning: return "running";
    case EndReason::kGoal: return "goal";
    case EndReason::kDuration: return "duration";
    case EndReason::kStalled: return "stalled";
    case EndReason::kSourceFinished: return "source_finished";
    case EndReason::kLeftWorld: return "left_world";
    case EndReason::kTippedOver: return "tipped_over";
  }
  return "running";
}

OutcomeTracker::OutcomeTracker(const OutcomeConfig& config, const Eigen::AlignedBox2d& footprint_R, const Aabb& bounds)
    : config_(config), footprint_R_(footprint_R), bounds_(bounds) {}

void OutcomeTracker::observe_scan(const LaserScan& s, const Pose2& X_WR) {
  // Vec2::polar, transform_point and inverse_transform_point as they are, with every cosine and sine
  // taken once: the bearings' while they stay the same, the two poses' once a scan.
  bearings_.update(s.bearing_rad);
  const Pose2Trig X_WL(s.origin_W), X_WR_trig(X_WR);
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.range_m[i] >= s.max_range_m) continue;
    const Vec2 hit_W = X_WL.transform_point({s.range_m[i] * bearings_.cos(i), s.range_m[i] * bearings_.sin(i)});
    const Vec2 p = X_WR_trig.inverse_transform_point(hit_W);
    const double dx = std::max({footprint_R_.min().x() - p.x, 0.0, p.x - footprint_R_.max().x()});
    const double dy = std::max({footprint_R_.min().y() - p.y, 0.0, p.y - footprint_R_.max().y()});
    const double least = min_clearance_m_.value_or(std::numeric_limits<double>::infinity());
    // hypot(dx, dy) >= max(dx, dy) (hypot is faithfully rounded): a gap no smaller needs no root
    if (std::max(dx, dy) >= least) continue;
    const double gap = std::hypot(dx, dy);
    if (gap < least) min_clearance_m_ = gap;
  }
}

EndReason OutcomeTracker::observe_tick(const OutcomeTick& tick, const std::vector<TrajectorySample>& trajectory) {
  const Pose2& p = tick.X_WR;
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.yaw) || !std::isfinite(tick.z_m))
    throw RunError("the simulation state is not finite at t = " + format_double(tick.t_s) + " s (physics blew up)");
  if (!trajectory.empty()) {
    const Pose2& q = trajectory.back().X_WR;
    distance_m_ += std::hypot(p.x - q.x, p.y - q.y);
  }
  if (tick.touching && !touching_) ++collisions_;
  touching_ = tick.touching;
  if (tick.touching) min_clearance_m_ = 0.0;

  // stall: moved less than stall_distance in the last stall_window (samples taken at the start of each tick)
  stalled_ = false;
  if (tick.t_s >= config_.stall_window_s - kTimeTolerance_s) {
    double far = 0.0;
    for (auto it = trajectory.rbegin(); it != trajectory.rend(); ++it) {
      if (tick.t_s - it->t_s > config_.stall_window_s + kTimeTolerance_s) break;
      far = std::max(far, std::hypot(p.x - it->X_WR.x, p.y - it->X_WR.y));
      if (far >= config_.stall_distance_m) break;  // moved enough: the samples further back cannot change that
    }
    stalled_ = far < config_.stall_distance_m;
  }
  if (goal_ && std::hypot(p.x - goal_->xy_W.x, p.y - goal_->xy_W.y) <= goal_->radius_m) reached_goal_ = true;

  EndReason verdict = EndReason::kRunning;
  if (tick.up_z < std::cos(config_.tip_angle_rad)) verdict = EndReason::kTippedOver;
  else if (!bounds_.contains_xy(p.x, p.y)) verdict = EndReason::kLeftWorld;
  else if (reached_goal_) verdict = EndReason::kGoal;
  else if (stop_when_stalled_ && stalled_) verdict = EndReason::kStalled;
  else if (tick.source_finished) verdict = EndReason::kSourceFinished;
  else if (duration_s_ && tick.t_s >= *duration_s_ - kTimeTolerance_s) verdict = EndReason::kDuration;
  if (verdict != EndReason::kRunning) end_ = verdict;
  return verdict;
}

Outcome OutcomeTracker::outcome(const Pose2& final_pose, double duration_s, double no_hit_clearance_m) const {
  Outcome o;
  o.reached_goal = reached_goal_;
  o.stalled = stalled_;
  o.final_pose = final_pose;
  o.distance_m = distance_m_;
  o.duration_s = duration_s;
  o.collisions = collisions_;
  o.min_clearance_m = min_clearance_m_.value_or(no_hit_clearance_m);
  o.end = end_;
  return o;
}

}  // namespace fuselab
