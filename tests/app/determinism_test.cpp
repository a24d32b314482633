// The same inputs and seed give the same bytes: two `fuselab drive` runs of the learned controller
// (laser, sonar, fusion, command mapping, drive, physics) in scenario1 write byte-identical
// trajectory.csv, trajectory.json (provenance included) and outcome.json. The runs are made in two
// different folders with the same relative --out, so that the command line is the same too.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "fuselab_process.h"

namespace {

using namespace fuselab::test;

struct DriveRun {
  Result r;
  std::string trajectory_csv, trajectory_json, outcome_json;
};

DriveRun drive(const std::vector<std::string>& extra) {
  TempDir tmp;
  const fs::path cwd = tmp.path() / "cwd", capture = tmp.path() / "capture";
  fs::create_directories(cwd);
  fs::create_directories(capture);
  std::vector<std::string> args = {"drive", FUSELAB_SOURCE_DIR "/worlds/scenario1.sdf", "--start", "0,0,0", "--duration", "20",
                                   "--out", "out"};
  args.insert(args.end(), extra.begin(), extra.end());
  DriveRun run;
  run.r = run_fuselab(args, cwd, capture);
  run.trajectory_csv = slurp(cwd / "out" / "trajectory.csv");
  run.trajectory_json = slurp(cwd / "out" / "trajectory.json");
  run.outcome_json = slurp(cwd / "out" / "outcome.json");
  return run;
}

TEST(Determinism, SameInputsAndSeedGiveByteIdenticalOutputs) {
  const std::vector<std::string> args = {"--weights", "avoid=1,wander=2", "--seed", "7"};
  const DriveRun a = drive(args), b = drive(args);
  ASSERT_EQ(a.r.exit_code, 0) << a.r.err;
  ASSERT_EQ(b.r.exit_code, 0) << b.r.err;
  // 20 s at the 0.1 s control period: a trajectory long enough to show a divergence.
  EXPECT_GT(std::count(a.trajectory_csv.begin(), a.trajectory_csv.end(), '\n'), 100);
  EXPECT_EQ(a.trajectory_csv, b.trajectory_csv);
  EXPECT_EQ(a.trajectory_json, b.trajectory_json);
  EXPECT_EQ(a.outcome_json, b.outcome_json);
}

TEST(Determinism, FixedCommandRunsAreByteIdentical) {
  const std::vector<std::string> args = {"--cmd", "0.4,0.3", "--seed", "3"};
  const DriveRun a = drive(args), b = drive(args);
  ASSERT_EQ(a.r.exit_code, 0) << a.r.err;
  ASSERT_EQ(b.r.exit_code, 0) << b.r.err;
  // slurp gives "" for a missing file: both runs must have written every file before they are compared
  for (const DriveRun* run : {&a, &b}) {
    ASSERT_FALSE(run->trajectory_csv.empty()) << "trajectory.csv missing or empty";
    ASSERT_FALSE(run->trajectory_json.empty()) << "trajectory.json missing or empty";
    ASSERT_FALSE(run->outcome_json.empty()) << "outcome.json missing or empty";
  }
  // 20 s at the 0.1 s control period: a header and 200 rows or so
  EXPECT_GT(std::count(a.trajectory_csv.begin(), a.trajectory_csv.end(), '\n'), 100);
  EXPECT_EQ(a.trajectory_csv, b.trajectory_csv);
  EXPECT_EQ(a.trajectory_json, b.trajectory_json);
  EXPECT_EQ(a.outcome_json, b.outcome_json);
}

// A whole demonstration (scripted teacher with its noise seed, recording) and the learning on it: the
// same experiment, demo and seed twice give byte-identical recording.csv, joystick.csv,
// trajectory.csv and outcome.json, and `fuselab learn --json` on them prints the same weights.
TEST(Determinism, DemonstrationAndLearningAreByteIdentical) {
  struct Demo {
    Result demo, learn;
    std::string recording, joystick, trajectory, outcome;
  };
  auto run = [] {
    TempDir tmp;
    const fs::path cwd = tmp.path() / "cwd", capture = tmp.path() / "capture";
    fs::create_directories(cwd);
    fs::create_directories(capture);
    Demo d;
    d.demo = run_fuselab({"demo", FUSELAB_SOURCE_DIR "/config/scenario1.yaml", "--demo", "medium", "--rep", "2", "--seed", "5",
                          "--out", "out"},
                         cwd, capture);
    d.recording = slurp(cwd / "out" / "recording.csv");
    d.joystick = slurp(cwd / "out" / "joystick.csv");
    d.trajectory = slurp(cwd / "out" / "trajectory.csv");
    d.outcome = slurp(cwd / "out" / "outcome.json");
    d.learn = run_fuselab({"learn", "out/recording.csv", "--behaviors", "avoid,wander", "--json"}, cwd, capture);
    return d;
  };
  const Demo a = run(), b = run();
  ASSERT_EQ(a.demo.exit_code, 0) << a.demo.err;
  ASSERT_EQ(b.demo.exit_code, 0) << b.demo.err;
  ASSERT_EQ(a.learn.exit_code, 0) << a.learn.err;
  EXPECT_GT(std::count(a.recording.begin(), a.recording.end(), '\n'), 50);
  EXPECT_EQ(a.recording, b.recording);
  EXPECT_EQ(a.joystick, b.joystick);
  EXPECT_EQ(a.trajectory, b.trajectory);
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_NE(a.learn.out.find("\"weights\""), std::string::npos) << a.learn.out;
  EXPECT_EQ(a.learn.out, b.learn.out);
}

}  // namespace
