// The parallel figure: worker processes that each run the demonstration-like run give a finite
// positive throughput, a worker whose run fails makes the figure fail, and the section's keys.
#include "bench/parallel.h"

#include <gtest/gtest.h>

#include "bench_test_inputs.h"

#include <algorithm>

#include "core/process.h"

#include <cmath>

#include "core/error.h"

namespace fuselab::bench {
namespace {

using testing_inputs::Inputs;
using testing_inputs::inputs;

TEST(PoolThroughput, TwoWorkersGiveAFinitePositiveThroughput) {
  const double t = pool_throughput(run_spec(inputs().in(), Pose2{0.5, -3.0, 0.0}, 0.5), 2);
  EXPECT_TRUE(std::isfinite(t));
  EXPECT_GT(t, 0.0);
}

TEST(PoolThroughput, AWorkerWhoseRunFailsFailsTheFigure) {
  // far outside the world: the run cannot measure its whole duration
  const RunSpec bad = run_spec(inputs().in(), Pose2{500.0, 500.0, 0.0}, 0.5);
  for (int jobs : {1, 2}) {
    testing::internal::CaptureStderr();
    EXPECT_THROW(pool_throughput(bad, jobs), ReportedFailure) << jobs;
    const std::string err = testing::internal::GetCapturedStderr();
    EXPECT_EQ(err.rfind("fuselab: run failed: ", 0), 0u) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << "one line: " << err;
  }
}

TEST(MeasureParallel, IsTheMedianOfItsRepetitionsWithItsKey) {
  const ParallelFigures f = measure_parallel(run_spec(inputs().in(), Pose2{0.5, -3.0, 0.0}, 0.5), 1, 2);
  EXPECT_EQ(f.jobs, 1);
  EXPECT_TRUE(std::isfinite(f.sim_s_per_wall_s));
  EXPECT_GT(f.sim_s_per_wall_s, 0.0);
  const nlohmann::json j = to_json(f);
  EXPECT_EQ(j.size(), 1u);
  EXPECT_EQ(j.at("sim_s_per_wall_s").get<double>(), f.sim_s_per_wall_s);
}

}  // namespace
}  // namespace fuselab::bench
