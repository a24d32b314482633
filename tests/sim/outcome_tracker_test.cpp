// OutcomeTracker on its own: path length, contacts begun, clearance, the stall and goal tests, the
// guards and the end verdict, from hand-made sequences of poses, scans and contacts whose figures are
// worked out by hand below.
#include "sim/outcome_tracker.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"
#include "core/rng.h"

namespace fuselab {
namespace {

constexpr double kPi = 3.141592653589793;

OutcomeConfig outcome_config() {
  OutcomeConfig c;
  c.stall_window_s = 5.0;
  c.stall_distance_m = 0.05;
  c.tip_angle_rad = kPi / 4;  // cos = 0.7071…
  return c;
}

// the robot's footprint in R: 0.2 m behind, 0.3 m ahead, 0.15 m to either side
Eigen::AlignedBox2d footprint() { return Eigen::AlignedBox2d(Eigen::Vector2d(-0.2, -0.15), Eigen::Vector2d(0.3, 0.15)); }

Aabb world_bounds() {
  Aabb b;
  b.min = Eigen::Vector3d(-10, -5, -1);
  b.max = Eigen::Vector3d(10, 5, 3);
  return b;
}

// Control ticks as Simulation::step() hands them over: the sample at the start of the tick (the pose
// the previous tick ended at), then the state after the physics.
struct Ticks {
  OutcomeTracker tracker{outcome_config(), footprint(), world_bounds()};
  std::vector<TrajectorySample> trajectory;
  Pose2 at;  // where the last tick ended
  double t_s = 0.0;

  EndReason tick(double t_next_s, const Pose2& to, bool touching = false, bool source_finished = false, double up_z = 1.0) {
    trajectory.push_back(TrajectorySample{t_s, at, 0.0, 0.0});
    OutcomeTick k;
    k.t_s = t_next_s;
    k.X_WR = to;
    k.z_m = 0.1;
    k.up_z = up_z;
    k.touching = touching;
    k.source_finished = source_finished;
    const EndReason r = tracker.observe_tick(k, trajectory);
    t_s = t_next_s;
    at = to;
    return r;
  }
};

TEST(OutcomeTracker, PathLengthSumsTheStepsFromEachTicksStartSample) {
  Ticks run;
  // (0,0) → (3,4) → (3,4) → (−3,−4) → (0,0): 5 + 0 + 10 + 5
  run.tick(0.1, Pose2{3, 4, 0});
  EXPECT_DOUBLE_EQ(run.tracker.distance_m(), 5.0);
  run.tick(0.2, Pose2{3, 4, 1.0});  // turning on the spot adds nothing
  EXPECT_DOUBLE_EQ(run.tracker.distance_m(), 5.0);
  run.tick(0.3, Pose2{-3, -4, 0});
  run.tick(0.4, Pose2{0, 0, 0});
  EXPECT_DOUBLE_EQ(run.tracker.distance_m(), 20.0);
  // without a sample there is no step to add
  OutcomeTracker empty(outcome_config(), footprint(), world_bounds());
  OutcomeTick k;
  k.t_s = 0.1;
  k.X_WR = Pose2{1, 1, 0};
  empty.observe_tick(k, {});
  EXPECT_EQ(empty.distance_m(), 0.0);
}

TEST(OutcomeTracker, AStillRobotIsStalledOnceTheWindowHasPassedNotBefore) {
  Ticks run;
  for (int k = 1; k <= 49; ++k) {
    run.tick(k / 10.0, Pose2{0, 0, 0});
    EXPECT_FALSE(run.tracker.stalled()) << "t " << k / 10.0;
  }
  run.tick(50 / 10.0, Pose2{0, 0, 0});  // t = 5.0 = the window
  EXPECT_TRUE(run.tracker.stalled());
}

TEST(OutcomeTracker, TheWindowIsFullWithin1e9Seconds) {
  for (double t : {5.0 - 5e-10, 5.0 - 2e-9}) {
    Ticks run;
    run.tick(t, Pose2{0, 0, 0});
    EXPECT_EQ(run.tracker.stalled(), t > 5.0 - 1e-9) << "t " << t;
  }
}

TEST(OutcomeTracker, ASampleExactlyOneWindowOldStillCountsAndOneTickOlderDoesNot) {
  Ticks run;
  run.tracker.set_stop_when_stalled(true);
  // 6 cm in the first tick (more than stall_distance_m), then still
  EXPECT_EQ(run.tick(0.1, Pose2{0.06, 0, 0}), EndReason::kRunning);
  for (int k = 2; k <= 50; ++k) EXPECT_EQ(run.tick(k / 10.0, Pose2{0.06, 0, 0}), EndReason::kRunning) << k;
  // t = 5.0: the sample at t = 0 (at the origin, 6 cm away) is exactly 5 s old, inside the window
  EXPECT_FALSE(run.tracker.stalled());
  // t = 5.1: it is 5.1 s old; every sample left in the window is where the robot is
  EXPECT_EQ(run.tick(5.1, Pose2{0.06, 0, 0}), EndReason::kStalled);
  EXPECT_TRUE(run.tracker.stalled());
  EXPECT_EQ(run.tracker.end(), EndReason::kStalled);
}

TEST(OutcomeTracker, StalledIsOnlyAnEndWhenAskedAndUnstallsWhenTheRobotMoves) {
  Ticks run;
  for (int k = 1; k <= 50; ++k) EXPECT_EQ(run.tick(k / 10.0, Pose2{0, 0, 0}), EndReason::kRunning);
  EXPECT_TRUE(run.tracker.stalled());
  run.tick(5.1, Pose2{0.05, 0, 0});  // 5 cm from every sample in the window: not less than stall_distance_m
  EXPECT_FALSE(run.tracker.stalled());
  EXPECT_EQ(run.tracker.end(), EndReason::kRunning);
}

TEST(OutcomeTracker, ClearanceIsTheSmallestGapBetweenTheFootprintAndALaserHit) {
  OutcomeTracker t(outcome_config(), footprint(), world_bounds());
  EXPECT_FALSE(t.min_clearance_m().has_value());
  EXPECT_EQ(t.outcome(Pose2{}, 0.0, 8.0).min_clearance_m, 8.0);  // no hit yet: the laser's max range

  // the robot at (1, 2) facing +y; the laser 0.1 m ahead of R's origin, at (1, 2.1)
  const Pose2 X_WR{1.0, 2.0, kPi / 2};
  LaserScan s;
  s.origin_W = Pose2{1.0, 2.1, kPi / 2};
  s.max_range_m = 8.0;
  // bearing 0, 1 m: the hit at (1, 3.1) is (1.1, 0) in R, 0.8 m ahead of the footprint's front
  // bearing atan2(0.45, 0.6), 0.75 m: (0.7, 0.45) in R, 0.4 m ahead and 0.3 m aside: hypot 0.5
  // bearing π at max range: no hit, whatever the footprint
  s.bearing_rad = {0.0, std::atan2(0.45, 0.6), kPi};
  s.range_m = {1.0, 0.75, 8.0};
  t.observe_scan(s, X_WR);
  ASSERT_TRUE(t.min_clearance_m().has_value());
  EXPECT_NEAR(*t.min_clearance_m(), 0.5, 1e-12);

  // bearing π/2, 0.5 m: the hit at (0.5, 2.1) is (0.1, 0.5) in R, 0.35 m left of the footprint
  s.bearing_rad = {kPi / 2};
  s.range_m = {0.5};
  t.observe_scan(s, X_WR);
  EXPECT_NEAR(*t.min_clearance_m(), 0.35, 1e-12);
  // a farther hit does not widen it
  s.range_m = {2.0};
  t.observe_scan(s, X_WR);
  EXPECT_NEAR(*t.min_clearance_m(), 0.35, 1e-12);
  EXPECT_NEAR(t.outcome(Pose2{}, 0.0, 8.0).min_clearance_m, 0.35, 1e-12);

  // bearing π, 0.2 m: the hit at (1, 1.9) is (−0.1, 0) in R, inside the footprint
  s.bearing_rad = {kPi};
  s.range_m = {0.2};
  t.observe_scan(s, X_WR);
  EXPECT_EQ(*t.min_clearance_m(), 0.0);
}

// The clearance over many random scans is the smallest hypot over every hit, worked out here
// the plain way: the tracker skips the root where a gap cannot be smaller, and that must not show.
TEST(OutcomeTracker, ClearanceOverRandomScansIsTheSmallestGapOfAllHits) {
  OutcomeTracker t(outcome_config(), footprint(), world_bounds());
  Rng rng(17);
  double expected = std::numeric_limits<double>::infinity();
  for (int scan = 0; scan < 200; ++scan) {
    const Pose2 X_WR{rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-kPi, kPi)};
    LaserScan s;
    s.origin_W = Pose2{X_WR.x + 0.1 * std::cos(X_WR.yaw), X_WR.y + 0.1 * std::sin(X_WR.yaw), X_WR.yaw};
    s.max_range_m = 8.0;
    for (int i = 0; i < 181; ++i) {
      s.bearing_rad.push_back(-kPi / 2 + kPi * i / 180.0);
      // far hits mostly, now and then one close enough to lower the clearance
      s.range_m.push_back(rng.uniform() < 0.02 ? rng.uniform(0.2, 1.0) : rng.uniform(1.0, 9.0));
    }
    t.observe_scan(s, X_WR);
    const Eigen::AlignedBox2d fp = footprint();
    for (int i = 0; i < 181; ++i) {
      if (s.range_m[i] >= s.max_range_m) continue;
      const double a = s.origin_W.yaw + s.bearing_rad[i];
      const double wx = s.origin_W.x + s.range_m[i] * std::cos(a), wy = s.origin_W.y + s.range_m[i] * std::sin(a);
      const double c = std::cos(X_WR.yaw), sn = std::sin(X_WR.yaw);
      const double px = c * (wx - X_WR.x) + sn * (wy - X_WR.y), py = -sn * (wx - X_WR.x) + c * (wy - X_WR.y);
      const double dx = std::max({fp.min().x() - px, 0.0, px - fp.max().x()});
      const double dy = std::max({fp.min().y() - py, 0.0, py - fp.max().y()});
      expected = std::min(expected, std::hypot(dx, dy));
    }
    ASSERT_TRUE(t.min_clearance_m().has_value());
    EXPECT_NEAR(*t.min_clearance_m(), expected, 1e-12) << "scan " << scan;
  }
  EXPECT_LT(expected, 0.5);
}

TEST(OutcomeTracker, AScanWithoutHitsLeavesNoClearance) {
  OutcomeTracker t(outcome_config(), footprint(), world_bounds());
  LaserScan s;
  s.max_range_m = 5.0;
  s.bearing_rad = {-1.0, 0.0, 1.0};
  s.range_m = {5.0, 5.0, 5.0};
  t.observe_scan(s, Pose2{});
  EXPECT_FALSE(t.min_clearance_m().has_value());
  EXPECT_EQ(t.outcome(Pose2{}, 0.0, 5.0).min_clearance_m, 5.0);
}

TEST(OutcomeTracker, ContactsBegunAreCountedAndTouchingMeansNoClearance) {
  Ticks run;
  const bool touching[] = {false, true, true, false, true, true, false};
  for (int k = 0; k < 7; ++k) run.tick((k + 1) / 10.0, Pose2{0, 0, 0}, touching[k]);
  EXPECT_EQ(run.tracker.collisions(), 2);
  ASSERT_TRUE(run.tracker.min_clearance_m().has_value());
  EXPECT_EQ(*run.tracker.min_clearance_m(), 0.0);
  EXPECT_EQ(run.tracker.outcome(Pose2{}, 0.7, 8.0).min_clearance_m, 0.0);
}

TEST(OutcomeTracker, TheGoalIsReachedInsideItsDiscAndStaysReached) {
  Ticks run;
  run.tracker.set_goal(Goal{Vec2{5.0, 0.0}, 0.3});
  EXPECT_EQ(run.tick(0.1, Pose2{4.6, 0, 0}), EndReason::kRunning);  // 0.4 m away
  EXPECT_FALSE(run.tracker.reached_goal());
  EXPECT_EQ(run.tick(0.2, Pose2{5.2, 0.2, 0}), EndReason::kGoal);  // hypot(0.2, 0.2) = 0.283 m away
  EXPECT_TRUE(run.tracker.reached_goal());
  EXPECT_EQ(run.tick(0.3, Pose2{4.0, 0, 0}), EndReason::kGoal);  // sticky
  EXPECT_EQ(run.tracker.end(), EndReason::kGoal);
}

TEST(OutcomeTracker, TheGuardsComeFirstTippedOverBeforeLeftTheWorld) {
  {
    Ticks run;
    run.tracker.set_goal(Goal{Vec2{0.0, 0.0}, 1.0});  // inside the goal, yet:
    EXPECT_EQ(run.tick(0.1, Pose2{0, 0, 0}, false, false, std::cos(kPi / 4) - 1e-6), EndReason::kTippedOver);
  }
  {
    Ticks run;
    EXPECT_EQ(run.tick(0.1, Pose2{0, 0, 0}, false, false, std::cos(kPi / 4) + 1e-6), EndReason::kRunning);  // 44.99°
    EXPECT_EQ(run.tick(0.2, Pose2{10.5, 0, 0}, false, false, 0.0), EndReason::kTippedOver);  // over and out
  }
  {
    Ticks run;
    EXPECT_EQ(run.tick(0.1, Pose2{10.0, 5.0, 0}), EndReason::kRunning);  // on the bounds' corner: inside
    EXPECT_EQ(run.tick(0.2, Pose2{10.0, 5.01, 0}), EndReason::kLeftWorld);
    EXPECT_EQ(run.tracker.end(), EndReason::kLeftWorld);
    // a verdict stays the end; a later tick without one says kRunning for itself only
    EXPECT_EQ(run.tick(0.3, Pose2{0, 0, 0}), EndReason::kRunning);
    EXPECT_EQ(run.tracker.end(), EndReason::kLeftWorld);
  }
}

TEST(OutcomeTracker, ANonFiniteStateThrowsWithTheTime) {
  for (int which = 0; which < 4; ++which) {
    Ticks run;
    OutcomeTick k;
    k.t_s = 1.5;
    k.X_WR = Pose2{1, 2, 0.5};
    k.z_m = 0.1;
    const double bad = which % 2 ? std::numeric_limits<double>::infinity() : std::nan("");
    if (which == 0) k.X_WR.x = bad;
    if (which == 1) k.X_WR.y = bad;
    if (which == 2) k.X_WR.yaw = bad;
    if (which == 3) k.z_m = bad;
    try {
      run.tracker.observe_tick(k, run.trajectory);
      ADD_FAILURE() << "no throw for " << which;
    } catch (const RunError& e) {
      EXPECT_NE(std::string(e.what()).find("not finite at t = 1.5 s"), std::string::npos) << e.what();
    }
  }
}

TEST(OutcomeTracker, TheEndVerdictsInTheirOrder) {
  {  // goal before stalled
    Ticks run;
    run.tracker.set_stop_when_stalled(true);
    run.tracker.set_goal(Goal{Vec2{0.0, 0.0}, 0.5});
    EXPECT_EQ(run.tick(5.0, Pose2{0, 0, 0}, false, true), EndReason::kGoal);
  }
  {  // stalled (when asked) before the source finished
    Ticks run;
    run.tracker.set_stop_when_stalled(true);
    EXPECT_EQ(run.tick(5.0, Pose2{0, 0, 0}, false, true), EndReason::kStalled);
  }
  {  // not asked: the source finished
    Ticks run;
    EXPECT_EQ(run.tick(5.0, Pose2{0, 0, 0}, false, true), EndReason::kSourceFinished);
    EXPECT_TRUE(run.tracker.stalled());
  }
  {  // the source finished before the duration
    Ticks run;
    run.tracker.set_duration(2.0);
    EXPECT_EQ(run.tick(2.0, Pose2{0, 0, 0}, false, true), EndReason::kSourceFinished);
  }
  {  // the duration, reached within 1e-9 s
    Ticks run;
    run.tracker.set_duration(2.0);
    EXPECT_EQ(run.tick(1.9, Pose2{1, 0, 0}), EndReason::kRunning);
    EXPECT_EQ(run.tick(2.0 - 2e-9, Pose2{2, 0, 0}), EndReason::kRunning);
    EXPECT_EQ(run.tick(2.0 - 5e-10, Pose2{3, 0, 0}), EndReason::kDuration);
  }
  {  // no duration: never
    Ticks run;
    EXPECT_EQ(run.tick(1e12, Pose2{1, 0, 0}), EndReason::kRunning);
    EXPECT_EQ(run.tracker.end(), EndReason::kRunning);
  }
}

TEST(OutcomeTracker, TheOutcomeCarriesTheFiguresAndTheGivenPoseAndDuration) {
  Ticks run;
  run.tracker.set_duration(0.2);
  run.tick(0.1, Pose2{3, 4, 0}, true);
  run.tick(0.2, Pose2{3, 4, 0});
  const Outcome o = run.tracker.outcome(Pose2{3, 4, 0.25}, 0.2, 8.0);
  EXPECT_EQ(o.distance_m, 5.0);
  EXPECT_EQ(o.collisions, 1);
  EXPECT_EQ(o.min_clearance_m, 0.0);
  EXPECT_EQ(o.duration_s, 0.2);
  EXPECT_EQ(o.final_pose.yaw, 0.25);
  EXPECT_FALSE(o.reached_goal);
  EXPECT_FALSE(o.stalled);
  EXPECT_EQ(o.end, EndReason::kDuration);
  EXPECT_STREQ(end_reason_name(o.end), "duration");
}

}  // namespace
}  // namespace fuselab
