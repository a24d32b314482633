// The bench's verdict on its own figures: a summary whose runs disagreed is broken, and says which
// figure and why; a healthy one is not.
#include <gtest/gtest.h>

#include "core/bench_verdict.h"

namespace {

using fuselab::bench_verdict_line;
using fuselab::broken_figures;

nlohmann::json healthy() {
  return {{"rtf", 1200.5}, {"run_repeats_identical", true}, {"camera_run_same_state_as_camera_off", true}};
}

TEST(BenchVerdict, AHealthySummaryHasNoBrokenFigure) { EXPECT_TRUE(broken_figures(healthy()).empty()); }

TEST(BenchVerdict, RepeatsThatDifferAreBroken) {
  nlohmann::json s = healthy();
  s["run_repeats_identical"] = false;
  const auto b = broken_figures(s);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].figure, "run_repeats_identical");
  EXPECT_EQ(bench_verdict_line(b),
            "bench: run_repeats_identical is false: two runs of the same inputs gave different states");
}

TEST(BenchVerdict, ACameraThatMovedTheRobotIsBroken) {
  nlohmann::json s = healthy();
  s["camera_run_same_state_as_camera_off"] = false;
  const auto b = broken_figures(s);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(bench_verdict_line(b),
            "bench: camera_run_same_state_as_camera_off is false: the run with the camera on ended in another state than "
            "with it off");
}

TEST(BenchVerdict, BothFalseAreNamedInOneLineInOrder) {
  nlohmann::json s = healthy();
  s["run_repeats_identical"] = false;
  s["camera_run_same_state_as_camera_off"] = false;
  const std::string line = bench_verdict_line(broken_figures(s));
  EXPECT_EQ(line.find('\n'), std::string::npos);
  const auto a = line.find("run_repeats_identical is false"), c = line.find("camera_run_same_state_as_camera_off is false");
  ASSERT_NE(a, std::string::npos) << line;
  ASSERT_NE(c, std::string::npos) << line;
  EXPECT_LT(a, c);
}

TEST(BenchVerdict, AMissingOrNonBooleanFigureIsBrokenToo) {
  nlohmann::json s = healthy();
  s.erase("run_repeats_identical");
  s["camera_run_same_state_as_camera_off"] = 1;
  const auto b = broken_figures(s);
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[0].why, "is missing from the summary");
  EXPECT_EQ(b[1].why, "is not true or false but 1");
  EXPECT_EQ(broken_figures(nlohmann::json::array()).size(), 2u);
}

}  // namespace
