// The demonstration-like run the step-loop figures are measured on: a short run lasts its duration,
// repeats in the same state, and its section has its keys; the medians of runs made by hand.
#include "bench/demo_run.h"

#include <gtest/gtest.h>

#include "bench_test_inputs.h"

#include <cmath>
#include <set>
#include <string>

#include "core/error.h"

namespace fuselab::bench {
namespace {

using testing_inputs::Inputs;
using testing_inputs::inputs;

TEST(DemoRun, RunsItsWholeDurationAndRecordsAPosePerTick) {
  const RunSpec spec = run_spec(inputs().in(), Pose2{0.5, -3.0, 0.0}, 1.0);
  const RunFigures f = demo_run(spec, nullptr);
  EXPECT_NEAR(f.sim_s, 1.0, 1e-9);
  EXPECT_GT(f.wall_s, 0.0);
  EXPECT_GE(f.poses.size(), 10u);  // 10 control ticks (and the start)
  EXPECT_EQ(f.laser_ticks, 10.0);
  EXPECT_EQ(f.frames, 0.0);  // camera off
  EXPECT_NE(f.hash, 0u);
  EXPECT_GT(f.poses.back().x, spec.start.x);  // wander drives down the corridor (+x)
}

TEST(DemoRun, ARunThatLeavesTheWorldIsNoFigure) {
  RunSpec spec = run_spec(inputs().in(), Pose2{0.5, -3.0, 0.0}, 1.0);
  spec.start = Pose2{500.0, 500.0, 0.0};
  EXPECT_ANY_THROW(demo_run(spec, nullptr));
}

TEST(DemoRun, TheSimulationHasTheBenchsBehaviorsWithTheirWeights) {
  const Inputs& i = inputs();
  const auto sim = make_demo_simulation(i.world, i.robot.model, i.robot.config, Pose2{0.5, -3.0, 0.0}, 1);
  ASSERT_EQ(sim->behavior_names().size(), 2u);
  EXPECT_EQ(sim->behavior_names()[0], "avoid");
  EXPECT_EQ(sim->behavior_names()[1], "wander");
  EXPECT_EQ(sim->weights()[0], 1.0);
  EXPECT_EQ(sim->weights()[1], 12.0);
}

TEST(SummaryOf, TakesTheMediansOfTheRuns) {
  std::vector<RunFigures> runs(3);
  const double wall[3] = {1.0, 4.0, 2.0}, setup[3] = {0.3, 0.1, 0.2};
  for (int k = 0; k < 3; ++k) {
    runs[static_cast<std::size_t>(k)].sim_s = 10.0;
    runs[static_cast<std::size_t>(k)].wall_s = wall[k];
    runs[static_cast<std::size_t>(k)].setup_s = setup[k];
    runs[static_cast<std::size_t>(k)].phases.seconds[StepPhaseTimes::kPhysics] = 0.01 * (k + 1);
  }
  const RunSummary s = summary_of(runs);
  EXPECT_DOUBLE_EQ(s.rtf, 5.0);  // rtf 10, 2.5, 5
  EXPECT_DOUBLE_EQ(s.setup_s, 0.2);
  EXPECT_DOUBLE_EQ(s.sim_s, 10.0);
  const nlohmann::json p = phases_json(runs);
  EXPECT_EQ(p.size(), static_cast<std::size_t>(StepPhaseTimes::kCount));
  EXPECT_DOUBLE_EQ(p["physics"].get<double>(), 2.0);  // 10, 20, 30 ms over 10 s
  EXPECT_DOUBLE_EQ(p["sense"].get<double>(), 0.0);
  EXPECT_THROW(summary_of({}), RunError);
}

TEST(MeasureRtf, AShortRunRepeatsIdenticallyWithFinitePositiveFigures) {
  const RtfFigures f = measure_rtf(run_spec(inputs().in(), Pose2{0.5, -3.0, 0.0}, 1.0), 2);
  EXPECT_TRUE(f.repeats_identical);
  ASSERT_EQ(f.summary.runs.size(), 2u);
  EXPECT_EQ(f.summary.runs[0].hash, f.summary.runs[1].hash);
  for (double v : {f.summary.rtf, f.summary.setup_s, f.summary.sim_s, f.peak_memory_mb}) {
    EXPECT_TRUE(std::isfinite(v));
    EXPECT_GT(v, 0.0);
  }
  const nlohmann::json j = to_json(f);
  std::set<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.insert(k);
  EXPECT_EQ(keys, (std::set<std::string>{"rtf", "run_sim_s", "run_setup_s", "run_state_hash", "run_repeats_identical",
                                         "run_solver_fallbacks", "phase_ms_per_sim_s", "peak_memory_mb_camera_off"}));
  EXPECT_EQ(j["run_repeats_identical"], true);
  EXPECT_EQ(j["run_state_hash"].get<std::uint64_t>(), f.summary.runs[0].hash);
}

}  // namespace
}  // namespace fuselab::bench
