// The whole summary on a short run (every section's keys, a healthy verdict) and the scaling
// section on a small plan; the scaling JSON's row keys from figures made by hand.
#include "bench/summary.h"

#include <gtest/gtest.h>

#include "bench_test_inputs.h"

#include <cmath>
#include <set>
#include <string>

#include "bench/laser.h"
#include "bench/scaling.h"
#include "core/bench_verdict.h"
#include "core/pose2_isometry.h"

namespace fuselab::bench {
namespace {

using testing_inputs::Inputs;
using testing_inputs::inputs;

TEST(MeasureBench, AShortRunHasEverySectionAndAHealthyVerdict) {
  BenchPlan plan;
  plan.duration_s = 1.0;
  plan.reps = 2;
  std::vector<std::string> stages;
  const nlohmann::json j = measure_bench(inputs().in(), plan, [&stages](const char* s) { stages.emplace_back(s); });
  EXPECT_TRUE(broken_figures(j).empty());
  EXPECT_EQ(j.at("run_repeats_identical"), true);
  for (const char* k : {"rtf", "laser_rays_per_s", "physics_steps_per_s", "rtf_camera", "rtf_camera_continuous",
                        "peak_memory_mb_camera_off", "peak_memory_mb_camera_on", "peak_memory_mb_process"}) {
    ASSERT_TRUE(j.contains(k)) << k;
    EXPECT_TRUE(std::isfinite(j[k].get<double>())) << k;
    EXPECT_GT(j[k].get<double>(), 0.0) << k;
  }
  EXPECT_FALSE(j.contains("scaling"));
  EXPECT_FALSE(j.contains("paper_reps20_jobs2"));
  EXPECT_TRUE(stages.empty());  // the paper is the only stage it names
  const nlohmann::json& s = j.at("settings");
  EXPECT_EQ(s.at("reps"), 2);
  EXPECT_EQ(s.at("duration_s"), 1.0);
  EXPECT_EQ(s.at("laser_samples"), inputs().robot.config.sensors.laser.samples);
  EXPECT_TRUE(s.at("renderer").is_string());
}

TEST(MeasureScaling, ASmallPlanHasARowPerSize) {
  const RunSpec spec = run_spec(inputs().in(), Pose2{0.5, -3.0, 0.0}, 0.5);
  const std::vector<Eigen::Isometry3d> X_WL = {isometry(Pose2{0.5, -3.0, 0.0}) * laser_mount(inputs().in())};
  ScalingPlan plan;
  plan.laser_samples = {91};
  plan.arena_obstacles = {10};
  plan.run_length_s = {0.5};
  plan.jobs = {1};
  const ScalingFigures f = measure_scaling(inputs().in(), spec, X_WL, 1, plan);
  ASSERT_EQ(f.laser_samples.count(91), 1u);
  ASSERT_EQ(f.arena_obstacles.count(10), 1u);
  ASSERT_EQ(f.run_length_s.count(0.5), 1u);
  ASSERT_EQ(f.jobs.count(1), 1u);
  for (double v : {f.laser_samples.at(91).rtf, f.laser_samples.at(91).laser_rays_per_s, f.arena_obstacles.at(10).rtf,
                   f.arena_obstacles.at(10).bullet_raytest_rays_per_s, f.run_length_s.at(0.5).rtf, f.run_length_s.at(0.5).setup_s,
                   f.jobs.at(1).sim_s_per_wall_s}) {
    EXPECT_TRUE(std::isfinite(v));
    EXPECT_GT(v, 0.0);
  }
  EXPECT_GT(f.arena_obstacles.at(10).laser_raytest_agree_1cm, 0.9);
}

TEST(ScalingJson, KeysEachRowBySize) {
  ScalingFigures f;
  f.laser_samples[181] = ScalingRow{100.0, 0.0, 1e6, 1e5, 0.0};
  f.arena_obstacles[1000] = ScalingRow{50.0, 0.0, 2e6, 2e5, 0.99};
  f.run_length_s[10.0] = ScalingRow{80.0, 0.2, 0.0, 0.0, 0.0};
  f.run_length_s[2.5] = ScalingRow{70.0, 0.1, 0.0, 0.0, 0.0};
  f.jobs[2] = ParallelFigures{2, 1.7};
  const nlohmann::json j = to_json(f);
  EXPECT_EQ(j.size(), 4u);
  EXPECT_EQ(j["laser_samples"]["181"], (nlohmann::json{{"rtf", 100.0}, {"laser_rays_per_s", 1e6}, {"bullet_raytest_rays_per_s", 1e5}}));
  EXPECT_EQ(j["arena_obstacles"]["1000"]["laser_raytest_agree_1cm"], 0.99);
  EXPECT_EQ(j["arena_obstacles"]["1000"].size(), 4u);
  EXPECT_EQ(j["run_length_s"]["10"], (nlohmann::json{{"rtf", 80.0}, {"setup_s", 0.2}}));
  EXPECT_EQ(j["run_length_s"]["2.5"]["setup_s"], 0.1);
  EXPECT_EQ(j["jobs"]["2"], (nlohmann::json{{"sim_s_per_wall_s", 1.7}}));
}

}  // namespace
}  // namespace fuselab::bench
