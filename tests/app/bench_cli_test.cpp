// `fuselab bench` on a healthy build: a short run (two repetitions of 1 simulated second, so that the repeats are compared) exits 0 with
// every figure printed and none of the figures broken_figures() looks at false. The other side of the
// verdict (a false figure gives exit 1 and its one line) is tests/core/bench_verdict_test.cpp: the
// product has no switch to break a run on purpose.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/bench_verdict.h"
#include "fuselab_process.h"

namespace {

using namespace fuselab::test;

TEST(BenchCli, AShortRunOnAHealthyBuildExitsZero) {
  TempDir tmp;
  const fs::path cwd = tmp.path() / "cwd", capture = tmp.path() / "capture";
  fs::create_directories(cwd);
  fs::create_directories(capture);
  const Result r = run_fuselab({"bench", "--json", "--reps", "2", "--duration", "1", "--world", FUSELAB_SOURCE_DIR "/worlds/scenario1.sdf"},
                               cwd, capture, std::chrono::seconds(300));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("run_repeats_identical"), true);
  EXPECT_EQ(j.at("camera_run_same_state_as_camera_off"), true);
  EXPECT_TRUE(fuselab::broken_figures(j).empty());
  EXPECT_GT(j.at("rtf").get<double>(), 0.0);
}

}  // namespace

namespace {

using namespace fuselab::test;

// `bench --teach`'s options: bad ones exit 2 with one line before any browser starts (the run and its
// output are tests/web/browser/bench_teach_test.py, which needs Chromium).
void expect_bad_input(const std::vector<std::string>& args, const std::string& needle) {
  TempDir tmp;
  const fs::path cwd = tmp.path() / "cwd", capture = tmp.path() / "capture";
  fs::create_directories(cwd);
  fs::create_directories(capture);
  const Result r = run_fuselab(args, cwd, capture, std::chrono::seconds(60));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.out, "");
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;  // one line
  EXPECT_EQ(r.err.rfind("fuselab: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
}

TEST(BenchCli, TeachPressesOutOfRangeIsBadInput) {
  expect_bad_input({"bench", "--teach", "--presses", "0"}, "--presses: must be 1..1000");
  expect_bad_input({"bench", "--teach", "--presses", "1001"}, "--presses: must be 1..1000");
}

TEST(BenchCli, PressesNeedTeachAndTeachExcludesTheSimulationBenchesOptions) {
  expect_bad_input({"bench", "--presses", "3"}, "--teach");
  expect_bad_input({"bench", "--teach", "--reps", "2"}, "--reps");
  expect_bad_input({"bench", "--teach", "--paper"}, "--paper");
}

}  // namespace
