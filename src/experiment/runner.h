#pragma once
/// \file Running an experiment: each demonstration and repetition is one unit (demonstrate → learn
/// with every method → validate every method's weights at every start). Units are independent, and so
/// is each validation once its demonstration's weights are known, so they run in any order, in worker
/// processes (app/cmd_experiment.cpp) and in shards, and the outputs are the same whatever the number
/// of jobs.
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/vec2.h"
#include "experiment/experiment.h"
#include "experiment/validation_outcome.h"
#include "learning/learn_result.h"
#include "render/image.h"
#include "robot/robot_model.h"
#include "sim/robot_config.h"
#include "sim/scene_builder.h"
#include "sim/simulation.h"
#include "world/world_desc.h"

namespace fuselab {

/// An experiment with its files loaded (shared read-only by every thread).
struct LoadedExperiment {
  Experiment experiment;
  WorldDesc world;
  WorldDesc validation_world;
  RobotConfig robot_config;
  RobotModel robot;
  std::vector<std::string> files;  ///< every input file, for provenance
  /// Width of the run's overhead snapshots, the world's bounds and margin across (`--snapshot-width`)
  /// (unit: pixels).
  int snapshot_width_px = kDefaultSnapshotWidth_px;
};
LoadedExperiment load_experiment_inputs(const std::string& path, const std::string& robot_config_override = "",
                                        const std::string& robot_override = "");

/// One start of the closed-loop reproduction diagnostic (docs/learning.md).
struct ReproductionStart {
  double t_s = 0.0;                ///< the recording's time the controller starts from (unit: s)
  double teacher_progress_m = 0.0; ///< the teacher's arc length over the horizon (unit: m)
  double progress_m = 0.0;         ///< the controller's, along the teacher's path (unit: m)
  int collisions = 0;
  bool success = false;            ///< progress ≥ share × the teacher's, no collision
};
/// The learned controller started from the demonstration's pose and speed every `every_s` of it,
/// driving `horizon_s`; a start succeeds when it gets along the teacher's path at least `share` as
/// far as the teacher did over the same time, without a collision.
struct Reproduction {
  std::optional<Method> method;  ///< nullopt until the caller names it
  std::vector<ReproductionStart> starts;
  int successes() const;
};
inline constexpr double kReproductionEvery_s = 5.0, kReproductionHorizon_s = 3.0, kReproductionShare = 0.8;

struct DemoResult {
  std::string demo;
  int rep = 0;
  std::uint64_t seed = 0;
  bool arrived = false;            ///< the teacher reached the route's end
  Outcome outcome;
  std::string recording_csv;
  std::string joystick_csv;
  std::vector<LearnResult> learned;  ///< one per experiment method, in its order
  Image snapshot;                    ///< overhead view at the end (empty when snapshots are off)
  std::string perception_csv;        ///< raw perception per tick (when asked for)
  std::string perception_json;
  std::vector<TrajectorySample> trajectory;  ///< the teacher's drive, one sample per control tick
  Reproduction reproduction;                 ///< the default method's (empty until reproduce() fills it)
};

struct ValidationResult {
  std::string demo;
  int rep = 0;
  Method method = Method::kLsq;
  std::string start;
  std::optional<ValidationOutcome> expected;  ///< nullopt when the experiment gives no expectation
  ValidationOutcome observed;
  bool success = false;
  std::vector<double> weights;
  Outcome outcome;
  Image snapshot;
  /// The robot's path in W, every kValidationPathEvery ticks and the last sample, each coordinate
  /// rounded to the centimetre (round(100·x)/100: shortest form "1.23"); kept (and written to the unit) for the default method's
  /// runs only, for the report's trajectory figures (empty for a run without an estimate).
  std::optional<std::vector<Vec2>> path_m;
};
inline constexpr int kValidationPathEvery = 5;  ///< control ticks (0.5 s at 10 Hz)

/// One generalisation run (experiment.h Generalization): the default method's weights in a generated
/// corridor of width_m.
struct GeneralizationResult {
  std::string demo;
  int rep = 0;
  Method method = Method::kLsq;
  double width_m = 0.0;
  std::optional<ValidationOutcome> expected;  ///< traversed / refused; nullopt inside the ambiguity band (not judged)
  ValidationOutcome observed;
  bool success = false;  ///< judged and observed == expected
  std::vector<double> weights;
  Outcome outcome;
};

struct UnitResult {
  DemoResult demo;
  std::vector<ValidationResult> validations;
  std::vector<GeneralizationResult> generalization;  ///< one per width (empty without the section)
};

/// Gets this process ready to draw the snapshots of `x`'s runs: loads libOSMesa and every mesh file
/// the runs draw (the robot's visuals, the worlds' mesh geometry) into the process's caches, so that
/// worker processes forked afterwards inherit them instead of each loading them again (~50 ms of
/// dlopen, and assimp's OBJ importer zero-fills a 16 MB read buffer per file: ~100 ms for the
/// Pioneer's six meshes in a fresh process, ~7 ms right after the worlds' parse has grown the heap).
/// Throws what load_osmesa() and load_mesh() throw.
void preload_snapshot_inputs(const LoadedExperiment& x);

/// The seed of one demonstration repetition (a pure function of the experiment seed and indices).
std::uint64_t unit_seed(std::uint64_t experiment_seed, std::size_t demo_index, int rep);

/// The index of demonstration `name` of `e`; InputError("--demo", 0, …) naming the ones it has when
/// there is none (`path`: the experiment's file, for the message).
std::size_t demonstration_index(const Experiment& e, const std::string& name, const std::string& path);

/// One demonstration: the scripted teacher drives, behaviors predict, the learner learns, all recorded.
/// Throws RunError when the robot leaves the world or tips over during it.
/// `before_step`, when given, is called with the simulation before each step and once after the last
/// (`demo --video` films through it); it must not change the run.
DemoResult run_demonstration(const LoadedExperiment& x, std::size_t demo_index, int rep, bool snapshot,
                             bool perception = false, const std::function<void(Simulation&)>& before_step = {});
/// The Simulation of demonstration `demo_index` as run_demonstration sets it up (its start, the
/// experiment's behaviors predicting, recording, learning, the demonstration's max_duration_s), with
/// `source` as the stick (run_demonstration: the scripted teacher; `fuselab teach`: the person's).
std::unique_ptr<Simulation> demonstration_simulation(const LoadedExperiment& x, std::size_t demo_index, std::uint64_t seed,
                                                     std::unique_ptr<JoystickSource> source, bool perception);
/// What run_demonstration returns, from a demonstration's simulation that ended or was stopped:
/// its outcome, recording, joystick log, perception log (when asked), every method's weights and the
/// overhead snapshot (when asked). `arrived` is true when the source finished. A method with no usable
/// record throws RunError, unless `no_usable_is_no_estimate`: it then gives estimated = false, NaN
/// weights for the free behaviors and the reason in no_estimate (a person's try is never a failure).
DemoResult demonstration_result(const LoadedExperiment& x, std::size_t demo_index, int rep, Simulation& sim, bool snapshot,
                                bool perception, bool no_usable_is_no_estimate = false);
/// The closed-loop reproduction of demonstration `d` by `weights` (Reproduction); the method's name
/// is the caller's. No start when the weights are not finite (no estimate).
Reproduction reproduce(const LoadedExperiment& x, const DemoResult& d, const std::vector<double>& weights);

/// One validation run of weights from `start`, judged by judge_run (experiment/judge.h). A run that
/// leaves the world ends there, observed left_world (never expected); one that tips over throws RunError.
/// With `keep_path` the result holds the robot's path (ValidationResult::path_m).
/// `after_step`, when given, is called with the simulation after each step (`fuselab teach` streams
/// the run through it); it must not change the run.
/// `controller`, when given, drives in place of the fused controller (Simulation::command_callback),
/// the behaviors still computed (with `weights`) for it to read; the run is judged the same way.
ValidationResult run_validation(const LoadedExperiment& x, const ValidationStart& start, const std::vector<double>& weights,
                                std::uint64_t seed, bool snapshot, bool keep_path = false,
                                const std::function<void(Simulation&)>& after_step = {},
                                const Simulation::Controller& controller = {});
/// Validation `k` of a unit whose demonstration gave `demo`: method k / starts with its weights
/// `weights` (demo.learned[method].weights), from start k % starts. Its result depends only on the
/// unit (demonstration, repetition, seed), k and the weights, so it may run anywhere once they are known.
/// Weights that are not all finite (no estimate) are not run: observed no_estimate (never expected),
/// success false.
ValidationResult run_unit_validation(const LoadedExperiment& x, const std::string& demo, int rep, std::uint64_t demo_seed,
                                     std::size_t k, const std::vector<double>& weights, bool snapshot,
                                     const std::function<void(Simulation&)>& after_step = {});
/// Number of validations of each unit of `e`: methods × starts.
std::size_t validations_per_unit(const Experiment& e);
/// The method (index into e.methods) whose weights validation `k` of a unit runs.
std::size_t validation_method(const Experiment& e, std::size_t k);
/// One unit: demonstration, learning, and the validation of every method's weights at every start.
UnitResult run_unit(const LoadedExperiment& x, std::size_t demo_index, int rep, bool snapshots);

/// The units (demonstration index, repetition) of this shard, in order: demo 0 rep 0, demo 0 rep 1, …
/// (unit index d·repetitions + r, kept when index % shard_count == shard_index).
std::vector<std::pair<std::size_t, int>> shard_units(const Experiment& e, int shard_index, int shard_count);

}  // namespace fuselab
