#pragma once
/// \file Every figure of `fuselab bench` in one JSON summary, in the order they are measured
/// (docs/performance.md); the command adds its arguments and the provenance, prints it and gives
/// the verdict (core/bench_verdict.h).
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "bench/bench_inputs.h"
#include "core/pose2.h"

namespace fuselab::bench {

struct BenchPlan {
  Pose2 start{0.5, -3.0, 0.0};         ///< the demonstration-like run's start (the narrow corridor's mouth)
  Pose2 camera_start{0.6, 0.0, 0.0};   ///< the camera-identification runs' start
  double duration_s = 40.0;            ///< simulated seconds of a run
  int reps = 5;                        ///< repetitions of each measurement
  bool scaling = false;                ///< also the scaling section
  bool paper = false;                  ///< also time `fuselab paper --reps 20 --jobs 2`
  std::string fuselab_exe = "/proc/self/exe";  ///< the binary the paper timing runs
};

/// Called with a description of what is being measured (for the command's signal message).
using StageFn = std::function<void(const char*)>;

/// Measures: the paper (plan.paper), the run camera off, the laser at its poses, the physics, the
/// camera, the scaling (plan.scaling), the process's peak memory; "settings" holds the run's setup
/// (duration, reps, dt, control period, solver, laser, sonar, camera, behaviors, renderer, …).
nlohmann::json measure_bench(const BenchInputs& in, const BenchPlan& plan, const StageFn& stage = {});

}  // namespace fuselab::bench
