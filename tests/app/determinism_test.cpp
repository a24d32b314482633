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
  EXPECT_EQ(a.trajectory_csv, b.trajectory_csv);
  EXPECT_EQ(a.outcome_json, b.outcome_json);
}

}  // namespace
