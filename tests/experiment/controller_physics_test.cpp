// The corridor physics, run through Simulation with the learned controller (fusion + command mapping):
// in worlds/scenario1.sdf with avoid at 1, the wander weight decides whether the Pioneer traverses a
// corridor from 0.6 m inside it; the weight needed grows as the corridor narrows and more weight never
// turns a traverse into a refusal. In worlds/scenario2.sdf with avoid + attract, the attract weight
// decides whether it pushes through the 1 m gap to the goal, and from the open any weight reaches it.
// The thresholds quoted come from config/scenario1.yaml and config/scenario2.yaml (measured with
// fuselab drive); the sweep weights sit well clear of them, so a model change that moves a threshold
// by a little does not flip a test, and one that breaks the physics does. The runs are judged by the
// validation's own judge (experiment/judge.h), so what is measured here is what the experiments see.
#include <gtest/gtest.h>

#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "behaviors/behavior_factory.h"
#include "experiment/judge.h"
#include "robot/robot_model.h"
#include "sim/robot_config.h"
#include "sim/simulation.h"
#include "world/sdf_loader.h"
#include "core/files.h"

namespace fuselab {
namespace {

const std::string kSource = FUSELAB_SOURCE_DIR;

struct Inputs {
  RobotConfig config;
  RobotModel robot;
};

const Inputs& inputs() {
  static const Inputs in = [] {
    Inputs i;
    i.config = load_robot_config(default_robot_config_path());
    i.robot = load_urdf(resolve_data_path(i.config.urdf).string());
    return i;
  }();
  return in;
}

const WorldDesc& scenario1() {
  static const WorldDesc w = load_sdf_world(kSource + "/worlds/scenario1.sdf");
  return w;
}
const WorldDesc& scenario2() {
  static const WorldDesc w = load_sdf_world(kSource + "/worlds/scenario2.sdf");
  return w;
}

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

/// How a corridor run from inside ended.
enum class CorridorResult { kTraversed, kBackedOut, kStalled, kTimedOut };

const char* name(CorridorResult r) {
  switch (r) {
    case CorridorResult::kTraversed: return "traversed";
    case CorridorResult::kBackedOut: return "backed out";
    case CorridorResult::kStalled: return "stalled";
    case CorridorResult::kTimedOut: return "timed out";
  }
  return "?";
}

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The corridors of scenario 1 run along +x from x = 0 to x = 5 m (worlds/scenario1.sdf header); a run
/// traverses once the robot is past x = 5.3 m and backs out once it is west of x = −0.2 m (the same
/// regions as config/scenario1.yaml's validation starts).
CorridorResult drive_corridor(double corridor_y_m, double wander_weight, std::uint64_t seed = 1) {
  const Inputs& in = inputs();
  Simulation sim(scenario1(), in.robot, in.config, Pose2{0.6, corridor_y_m, 0.0}, seed);
  sim.add_behavior(make_behavior("avoid", YAML::Node(), "test"), 1.0);
  sim.add_behavior(make_behavior("wander", YAML::Node(), "test"), wander_weight);
  sim.command_controller();
  sim.set_stop_when_stalled(true);
  sim.set_duration(60.0);
  switch (run_corridor(sim, Region{5.3, kInf, -kInf, kInf}, Region{-kInf, -0.2, -kInf, kInf})) {
    case CorridorEnd::kTraversed: return CorridorResult::kTraversed;
    case CorridorEnd::kBackedOut: return CorridorResult::kBackedOut;
    case CorridorEnd::kEnded: break;
  }
  return sim.end_reason() == EndReason::kStalled ? CorridorResult::kStalled : CorridorResult::kTimedOut;
}

constexpr double kNarrowY = -3.0, kMediumY = 0.0, kWideY = 3.0;

TEST(CorridorPhysics, LargeWanderWeightTraversesTheNarrowCorridorSmallOneRefuses) {
  // narrow 0.7 m: traversed from about 13, refused at 12 and below (config/scenario1.yaml)
  const CorridorResult big = drive_corridor(kNarrowY, 20.0);
  EXPECT_EQ(big, CorridorResult::kTraversed) << name(big);
  const CorridorResult small = drive_corridor(kNarrowY, 5.0);
  // a refusal is a back-out or a stall, not a robot still wandering inside at the end
  EXPECT_TRUE(small == CorridorResult::kBackedOut || small == CorridorResult::kStalled) << name(small);
}

struct Sweep {
  std::vector<double> weights;
  std::vector<CorridorResult> results;
  /// Largest weight that did not traverse below the first that did (the threshold's lower bracket).
  double refused_below() const {
    double r = 0.0;
    for (std::size_t i = 0; i < weights.size() && results[i] != CorridorResult::kTraversed; ++i) r = weights[i];
    return r;
  }
  /// Smallest weight that traversed (the upper bracket); +inf when none did.
  double traversed_from() const {
    for (std::size_t i = 0; i < weights.size(); ++i)
      if (results[i] == CorridorResult::kTraversed) return weights[i];
    return 1e300;
  }
  std::string describe() const {
    std::string s;
    for (std::size_t i = 0; i < weights.size(); ++i) s += std::to_string(weights[i]) + ":" + name(results[i]) + " ";
    return s;
  }
};

Sweep sweep(double corridor_y_m, const std::vector<double>& weights) {
  Sweep s;
  s.weights = weights;
  for (double w : weights) s.results.push_back(drive_corridor(corridor_y_m, w));
  return s;
}

TEST(CorridorPhysics, ThresholdGrowsAsTheCorridorNarrowsAndMoreWeightNeverRefuses) {
  // Weights in increasing order, a few per corridor around each measured threshold (narrow ~13,
  // medium ~4, wide ~0.6) and well above it.
  const Sweep narrow = sweep(kNarrowY, {3.0, 8.0, 10.0, 16.0, 20.0, 30.0});
  const Sweep medium = sweep(kMediumY, {0.3, 1.5, 2.5, 6.0, 10.0, 20.0});
  const Sweep wide = sweep(kWideY, {0.1, 0.3, 1.0, 2.0, 5.0, 20.0});
  for (const Sweep* s : {&narrow, &medium, &wide}) {
    SCOPED_TRACE(s->describe());
    // monotone: once a weight traverses, every larger one does
    bool traversed = false;
    for (CorridorResult r : s->results) {
      if (traversed) {
        EXPECT_EQ(r, CorridorResult::kTraversed);
      }
      traversed = traversed || r == CorridorResult::kTraversed;
    }
    // the threshold is bracketed inside the sweep: its smallest weight refuses, its largest traverses
    EXPECT_NE(s->results.front(), CorridorResult::kTraversed);
    EXPECT_EQ(s->results.back(), CorridorResult::kTraversed);
  }
  SCOPED_TRACE("narrow " + narrow.describe() + "| medium " + medium.describe() + "| wide " + wide.describe());
  std::cerr << "[measured] narrow " << narrow.describe() << "\n[measured] medium " << medium.describe()
            << "\n[measured] wide " << wide.describe() << "\n";
  // the brackets are disjoint and ordered: the narrow corridor refuses a weight the medium one already
  // traverses with, and likewise medium against wide
  EXPECT_GE(narrow.refused_below(), medium.traversed_from());
  EXPECT_GE(medium.refused_below(), wide.traversed_from());
  EXPECT_GT(narrow.traversed_from(), medium.traversed_from());
  EXPECT_GT(medium.traversed_from(), wide.traversed_from());
}

struct GoalRun {
  bool reached = false;
  Pose2 final_pose;
  int collisions = 0;
};

/// Scenario 2: avoid at 1 + attract, the goal disc (6, 0) with radius 1 m (config/scenario2.yaml).
GoalRun drive_to_goal(const Pose2& start, double attract_weight) {
  const Inputs& in = inputs();
  Simulation sim(scenario2(), in.robot, in.config, start, 1);
  sim.add_behavior(make_behavior("avoid", YAML::Node(), "test"), 1.0);
  sim.add_behavior(make_behavior("attract", YAML::Node(), "test"), attract_weight);
  sim.command_controller();
  sim.set_stop_when_stalled(true);
  sim.set_duration(60.0);
  ValidationStart goal;
  goal.judge = Judge::kGoal;
  goal.goal = Goal{{6.0, 0.0}, 1.0};
  const ValidationOutcome judged = judge_run(sim, goal);
  const Outcome o = sim.outcome();
  EXPECT_EQ(judged == OutcomeKind::kReachedGoal, o.reached_goal) << judged;
  return {judged == OutcomeKind::kReachedGoal, o.final_pose, o.collisions};
}

TEST(GapPhysics, LargeAttractWeightGoesThroughTheGapSmallOneStopsAtTheMouth) {
  // the gap's mouth is at x = 0; pushed through from (−1.2, 0) at 160, not at 140 (config/scenario2.yaml)
  const GoalRun big = drive_to_goal(Pose2{-1.2, 0.0, 0.0}, 250.0);
  EXPECT_TRUE(big.reached) << "final " << big.final_pose.x << ", " << big.final_pose.y;
  EXPECT_GT(big.final_pose.x, 4.0);  // the goal disc is past the corridor's end (x = 4)
  const GoalRun small = drive_to_goal(Pose2{-1.2, 0.0, 0.0}, 60.0);
  EXPECT_FALSE(small.reached);
  EXPECT_LT(small.final_pose.x, 0.5) << "final " << small.final_pose.x << ", " << small.final_pose.y;
}

TEST(GapPhysics, EitherWeightReachesTheGoalFromTheOpen) {
  for (double w : {60.0, 250.0}) {
    const GoalRun r = drive_to_goal(Pose2{5.0, 3.5, -75.0 * kDegToRad}, w);
    EXPECT_TRUE(r.reached) << "attract " << w << " final " << r.final_pose.x << ", " << r.final_pose.y;
    const double dx = r.final_pose.x - 6.0, dy = r.final_pose.y;
    EXPECT_LE(dx * dx + dy * dy, 1.0) << "attract " << w;
  }
}

}  // namespace
}  // namespace fuselab
