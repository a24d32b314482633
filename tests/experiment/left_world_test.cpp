// A robot that leaves the world in an experiment: a validation run ends there, observed left_world, a
// failure whatever was expected; a demonstration whose teacher drives the robot out fails the run.
// The world is tests/data/worlds/open_wall.sdf: one 6 m wall through the origin at 45° on a ground
// plane, bounds |x|, |y| <= (3 + 0.1) cos 45° + 5 = 7.192 m. From (1, -1) facing south-east nothing is
// within 2 m and the front is free, so avoid + wander drives straight out at 0.3 m/s (docs/formats.md).
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "experiment/report.h"
#include "experiment/runner.h"
#include "support/expect_input_error.h"

namespace fuselab {
namespace {

namespace fs = std::filesystem;

struct TempDir {
  fs::path path;
  TempDir() {
    std::string t = (fs::temp_directory_path() / "fuselab_open_world_XXXXXX").string();
    path = ::mkdtemp(t.data());
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

const double kBound = 3.1 * std::cos(M_PI / 4) + 5.0;

// An experiment in the open world: one short demonstration, one corridor start whose exit is on the
// far side of the wall (north-west) and which expects `expected` for the demonstration.
std::string experiment_yaml(const std::string& expected) {
  return "name: open\n"
         "world: " FUSELAB_TEST_DATA_DIR "/worlds/open_wall.sdf\n"
         "behaviors: [avoid, wander]\n"
         "methods: [knee]\n"
         "default_method: knee\n"
         "learning: {bootstrap_resamples: 0}\n"
         "demonstrations:\n"
         "  - name: out\n"
         "    start: [1.0, -1.0, -45]\n"
         "    route: {waypoints: [[2.0, -2.0]]}\n"
         "validation:\n"
         "  max_duration_s: 60\n"
         "  starts:\n"
         "    - name: se\n"
         "      start: [1.0, -1.0, -45]\n"
         "      exit: [-2.0, -1.0, 1.0, 2.0]\n"
         "      expect: {out: " + expected + "}\n";
}

LoadedExperiment load(const TempDir& dir, const std::string& expected) {
  const fs::path p = dir.path / "open.yaml";
  std::ofstream(p) << experiment_yaml(expected);
  return load_experiment_inputs(p.string());
}

bool outside(const Pose2& p) { return std::abs(p.x) > kBound || std::abs(p.y) > kBound; }

TEST(LeftWorld, AValidationThatLeavesTheWorldIsObservedLeftWorldAndFails) {
  TempDir dir;
  const LoadedExperiment x = load(dir, "traversed");
  const ValidationResult v = run_unit_validation(x, "out", 0, 7, 0, {1.0, 1.0}, false);
  EXPECT_EQ(outcome_name(v.expected), "traversed");
  EXPECT_EQ(v.observed.name(), "left_world");
  EXPECT_FALSE(v.success);
  EXPECT_EQ(v.outcome.end, EndReason::kLeftWorld);
  EXPECT_TRUE(outside(v.outcome.final_pose)) << v.outcome.final_pose.x << ", " << v.outcome.final_pose.y;
  // straight at 0.3 m/s after the 1 s ramp (0.5 s lost) from (1, -1) to x = 7.192
  EXPECT_NEAR(v.outcome.duration_s, (kBound - 1.0) * std::sqrt(2.0) / 0.3 + 0.5, 0.3);

  // validation.csv lists it as a failure with the observed outcome, and the success count has it
  UnitResult u;
  u.demo.demo = "out";
  u.validations.push_back(v);
  ExperimentDescriptor d;
  d.name = "open";
  d.behaviors = x.experiment.behaviors;
  d.methods = x.experiment.methods;
  d.default_method = Method::kKnee;
  d.demos = {"out"};
  d.starts = {"se"};
  const ExperimentSummary s = summarize(d, {UnitRecord::from_json(unit_json("open", u), "unit")});
  EXPECT_EQ(validation_csv({&s}), "scenario,demo,rep,method,start,expected,observed,success\n"
                                  "open,out,1,knee,se,traversed,left_world,0\n");
  EXPECT_EQ(s.success_count(Method::kKnee).rows, 1);
  EXPECT_EQ(s.success_count(Method::kKnee).successes, 0);
}

TEST(LeftWorld, NoStartMayExpectLeavingTheWorld) {
  TempDir dir;
  // line 17 of experiment_yaml: "      expect: {out: left_world}"
  EXPECT_INPUT_ERROR(load(dir, "left_world"), (dir.path / "open.yaml").string(), 17,
                     "expect.out: 'left_world' is not an outcome of a corridor start")
      << "an expectation of left_world was accepted";
}

TEST(LeftWorld, ATeacherWhoDrivesTheRobotOutOfTheWorldFailsTheDemonstration) {
  TempDir dir;
  LoadedExperiment x = load(dir, "traversed");
  // the loader keeps routes inside the walls; past them, the teacher drives straight out of the world
  x.experiment.demonstrations[0].route.waypoints_W = {{9.0, -9.0}};
  try {
    run_demonstration(x, 0, 0, false);
    FAIL() << "the demonstration did not fail";
  } catch (const RunError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("open demonstration 'out' rep 1: the robot left the world at t = "), std::string::npos) << m;
  }
  // the route as loaded stays inside and arrives
  const LoadedExperiment ok = load(dir, "traversed");
  EXPECT_TRUE(run_demonstration(ok, 0, 0, false).arrived);
}

}  // namespace
}  // namespace fuselab
