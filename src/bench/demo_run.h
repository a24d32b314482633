#pragma once
/// \file The demonstration-like run every `fuselab bench` figure of the step loop is measured on
/// (docs/performance.md): laser 10 Hz, sonar, avoid + wander (wander 12, the narrow corridor's
/// learned weight) as the controller, the online learner and the recording; the camera off, in
/// Simulation's identification mode, or rendering and searching a frame at the camera's rate.
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/bench_inputs.h"
#include "core/pose2.h"
#include "render/camera_view.h"
#include "render/renderer.h"
#include "render/scene.h"
#include "sim/simulation.h"

namespace fuselab::bench {

/// One demonstration-like run.
struct RunSpec {
  const WorldDesc* world = nullptr;
  const RobotModel* robot = nullptr;
  RobotConfig config;
  Pose2 start;
  double duration_s = 40.0;
  // kIdentify: Simulation's own camera identification mode (robot config `identification: {mode:
  // camera}`): the PTZ turns and zooms onto each bright laser patch and reads its bands at the camera's
  // frame rate while a look is under way. kContinuous: the bench renders a frame from the camera link
  // at the camera's rate all run long (wide open) and searches it for bands.
  enum class Camera { kOff, kIdentify, kContinuous } camera = Camera::kOff;
  std::uint64_t seed = 1;
};

/// The run of `in` from `start` for `duration_s`, camera off.
RunSpec run_spec(const BenchInputs& in, const Pose2& start, double duration_s);

/// What one run measured.
struct RunFigures {
  double sim_s = 0.0, wall_s = 0.0, setup_s = 0.0;
  double frames = 0.0, ids_decoded = 0.0;  // frames rendered, frames whose bands read an id
  double looks = 0.0, beacons_identified = 0.0;  // identify: finished looks, beacons with a confirmed id
  double frame_scene_s = 0.0, frame_render_s = 0.0, frame_decode_s = 0.0;  // continuous: wall time of each part
  std::vector<std::pair<CameraView, std::vector<SceneItem>>> frame_views;  // continuous: what each frame drew
  double laser_ticks = 0.0, laser_ticks_tilted = 0.0;  // ticks whose laser tilt is past the planar tolerance
  StepPhaseTimes phases;
  std::vector<Pose2> poses;  // ground-truth X_WR per tick
  std::uint64_t hash = 0;
  int solver_fallbacks = 0;  // Dantzig solves that fell back to sequential impulses
};

/// The run's Simulation before its first step: avoid 1 + wander 12 as the controller, recording and
/// the online learner on (the micro-benchmark of the step loop, bench/sim_bench.cpp, steps one too).
std::unique_ptr<Simulation> make_demo_simulation(const WorldDesc& world, const RobotModel& robot, const RobotConfig& config,
                                                 const Pose2& start, std::uint64_t seed);

/// Makes the run (kContinuous renders with `renderer`, the others take nullptr). Throws RunError when
/// the run ends before its duration: a benchmark measures the loop over its whole duration.
RunFigures demo_run(const RunSpec& spec, Renderer* renderer);

/// The medians over repetitions of one run.
struct RunSummary {
  double rtf = 0.0, setup_s = 0.0, sim_s = 0.0;
  std::vector<RunFigures> runs;
};

/// The medians of runs already made (not empty).
RunSummary summary_of(std::vector<RunFigures> runs);
/// `reps` runs of `spec`, one after the other.
RunSummary repeat_run(const RunSpec& spec, Renderer* renderer, int reps);
/// {phase: median over the runs of its milliseconds per simulated second}.
nlohmann::json phases_json(const std::vector<RunFigures>& runs);

/// The `fuselab bench` section of the run camera off.
struct RtfFigures {
  RunSummary summary;
  bool repeats_identical = false;  ///< every repetition ended in the first one's state
  double peak_memory_mb = 0.0;     ///< the process's peak after the runs (one run's, when first)
};

/// `reps` runs of `spec` (camera off).
RtfFigures measure_rtf(const RunSpec& spec, int reps);

/// rtf, run_sim_s, run_setup_s, run_state_hash, run_repeats_identical, run_solver_fallbacks,
/// phase_ms_per_sim_s, peak_memory_mb_camera_off.
nlohmann::json to_json(const RtfFigures& f);

}  // namespace fuselab::bench
