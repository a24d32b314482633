// The runner's via judge on scenario 3, with real drives: the generated fork world and the experiment
// load, and weight pairs chosen deep inside the regions of the outcome map in docs/learning.md
// (`fuselab map config/scenario3.yaml ...`, seed 3) give the way the map shows.
#include "experiment/runner.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/csv.h"
#include "core/error.h"
#include "world/generators.h"
#include "world/sdf_loader.h"

namespace fuselab {
namespace {

const std::string kSource = FUSELAB_SOURCE_DIR;
constexpr double kPi = 3.14159265358979323846;

const LoadedExperiment& scenario3() {
  static const LoadedExperiment x = load_experiment_inputs(kSource + "/config/scenario3.yaml");
  return x;
}

const ValidationStart& start_named(const std::string& name) {
  for (const auto& s : scenario3().experiment.validation)
    if (s.name == name) return s;
  throw std::runtime_error("no start " + name);
}

TEST(Scenario3, TheGeneratedWorldAndTheExperimentLoad) {
  ForkOptions o;
  o.world_name = "scenario3";
  const WorldDesc w = parse_sdf_world(generate_fork(o), "scenario3.sdf");
  EXPECT_EQ(w.models.size(), 9u);
  const LoadedExperiment& x = scenario3();
  EXPECT_EQ(x.world.name, "scenario3");
  EXPECT_EQ(x.world.models.size(), w.models.size());
  EXPECT_EQ(x.experiment.behaviors.size(), 3u);
  EXPECT_EQ(x.experiment.validation.size(), 3u);
}

// The demonstrations: both teachers arrive without touching a wall, and attract is zero exactly where
// the geometry hides the goal: the fiducial's face (x = 4.9) more than the laser's 8 m from the laser
// (18 mm ahead of the axle), i.e. axle x < -3.118, and, on the detour, behind the block (north of the
// fork and west of x = 2, where the line to (5, 0) from y = 3 crosses the block's top y = 2 at
// x + (5 - x)/3 < 3).
TEST(Scenario3Demonstrations, BothTeachersArriveAndTheGoalIsOutOfSightWhereTheGeometrySays) {
  const LoadedExperiment& x = scenario3();
  for (std::size_t d = 0; d < 2; ++d) {
    const DemoResult r = run_demonstration(x, d, 0, false);
    SCOPED_TRACE(r.demo);
    EXPECT_TRUE(r.arrived);
    EXPECT_EQ(r.outcome.collisions, 0);
    EXPECT_GT(r.outcome.min_clearance_m, 0.1);
    const CsvTable t = parse_csv(r.recording_csv, r.demo + ".csv");
    const int cx = t.require_column("x_m"), cy = t.require_column("y_m"), ax = t.require_column("attract_x"),
              ay = t.require_column("attract_y");
    int hidden = 0, seen = 0;
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
      const double px = t.number(i, cx), py = t.number(i, cy);
      const bool zero = t.number(i, ax) == 0.0 && t.number(i, ay) == 0.0;
      if (px < -3.2 || (d == 1 && py > 0.7 && px < 1.9)) {
        EXPECT_TRUE(zero) << "attract at (" << px << ", " << py << ")";
        ++hidden;
      }
      if (d == 0 && px > -3.0) {  // on the axis, in range: straight ahead
        EXPECT_FALSE(zero) << "no attract at (" << px << ", " << py << ")";
        ++seen;
      }
      // the east leg's last stretch and the goal area's top, heading east: the goal at -50° (x = 2.3)
      // to -80° (x = 4.5); further east it passes the scan's -90° edge while the teacher turns south
      if (d == 1 && px > 2.3 && px < 4.5 && py > 2.0) {
        EXPECT_FALSE(zero) << "no attract at (" << px << ", " << py << ")";
        ++seen;
      }
    }
    EXPECT_GT(hidden, d == 0 ? 50 : 300);
    EXPECT_GT(seen, d == 0 ? 200 : 60);
  }
}

// avoid, wander, attract; the experiment's seed, as the map in docs/learning.md.
ValidationResult drive(const std::string& start, double wander, double attract) {
  return run_validation(scenario3(), start_named(start), {1.0, wander, attract}, scenario3().experiment.seed, false);
}

TEST(Scenario3ViaJudge, StrongGoalModerateWanderTakesTheNarrowWay) {
  // Map cell wander 1, attract 562: N from the fork and from the approach.
  for (const char* s : {"fork", "approach"}) {
    SCOPED_TRACE(s);
    const ValidationResult v = drive(s, 1.0, 562.0);
    EXPECT_EQ(v.observed.name(), "via_narrow");
    EXPECT_TRUE(v.outcome.reached_goal);
    EXPECT_LE(std::hypot(v.outcome.final_pose.x - 5.0, v.outcome.final_pose.y), 1.0);
  }
}

TEST(Scenario3ViaJudge, WeakGoalStrongWanderTakesTheDetour) {
  // Map cell wander 10, attract 10: D from the fork and from the approach.
  for (const char* s : {"fork", "approach"}) {
    SCOPED_TRACE(s);
    const ValidationResult v = drive(s, 10.0, 10.0);
    EXPECT_EQ(v.observed.name(), "via_detour");
    EXPECT_TRUE(v.outcome.reached_goal);
  }
}

TEST(Scenario3ViaJudge, OneWeightChangedFlipsTheWay) {
  // From the narrow cell (1, 562): attract down to 10 gives the detour; from the approach, wander
  // up to 31.6 does too (docs/learning.md, the separation).
  EXPECT_EQ(drive("fork", 1.0, 10.0).observed.name(), "via_detour");
  EXPECT_EQ(drive("approach", 31.6, 562.0).observed.name(), "via_detour");
}

TEST(Scenario3ViaJudge, TooLittleWanderStopsAndTheRunSaysSo) {
  // wander 0.178, attract 10: avoid wins at the fork; the robot never reaches the goal.
  const ValidationResult v = drive("fork", 0.178, 10.0);
  EXPECT_EQ(v.observed.name(), "stopped");
  EXPECT_FALSE(v.outcome.reached_goal);
}

TEST(Scenario3ViaJudge, TheGoalThroughNoRegionIsReachedGoal) {
  // From inside the goal area, facing south with the goal 27° to the left: no region on the way.
  ValidationStart s = start_named("fork");
  s.name = "goal_area";
  s.start = Pose2{4.0, 2.0, -kPi / 2};
  const ValidationResult v = run_validation(scenario3(), s, {1.0, 1.0, 100.0}, 3, false);
  EXPECT_EQ(v.observed.name(), "reached_goal");
  // The same run with the start inside a region: the start pose counts as entered.
  s.via[1].box = {3.5, 4.5, 1.5, 2.5};
  EXPECT_EQ(run_validation(scenario3(), s, {1.0, 1.0, 100.0}, 3, false).observed.name(), "via_detour");
}

// The path a validation keeps for the report's figures: from the start pose, a sample every
// kValidationPathEvery ticks and the last one, to the centimetre, ending at the outcome's final pose.
TEST(ValidationPath, StartsAtTheStartEndsAtTheFinalPoseAndIsRoundedToTheCentimetre) {
  const ValidationStart s = start_named("fork");
  const ValidationResult v = run_validation(scenario3(), s, {1.0, 1.0, 100.0}, 3, false, /*keep_path=*/true);
  ASSERT_TRUE(v.path_m.has_value());
  const std::vector<Vec2>& p = *v.path_m;
  const std::size_t ticks = static_cast<std::size_t>(std::lround(v.outcome.duration_s / 0.1)) + 1;  // samples, 10 Hz
  EXPECT_EQ(p.size(), (ticks - 1) / kValidationPathEvery + 1 + ((ticks - 1) % kValidationPathEvery != 0));
  EXPECT_NEAR(p.front().x, s.start.x, 0.005 + 1e-3);  // the first sample is the start, where the robot settles
  EXPECT_NEAR(p.front().y, s.start.y, 0.005 + 1e-3);
  EXPECT_NEAR(p.back().x, v.outcome.final_pose.x, 0.005 + 1e-12);
  EXPECT_NEAR(p.back().y, v.outcome.final_pose.y, 0.005 + 1e-12);
  for (const Vec2& q : p) {
    EXPECT_EQ(q.x, std::round(100.0 * q.x) / 100.0);
    EXPECT_EQ(q.y, std::round(100.0 * q.y) / 100.0);
  }
}

}  // namespace
}  // namespace fuselab
