#pragma once
/// \file Judging a validation run (docs/experiments.md): the one place that steps a Simulation and
/// says which outcome the run gave, for corridor, goal and via starts.
#include <functional>
#include <optional>

#include "experiment/experiment.h"
#include "experiment/region.h"
#include "experiment/validation_outcome.h"
#include "sim/simulation.h"

namespace fuselab {

/// How a corridor run ended.
enum class CorridorEnd {
  kTraversed,  ///< the robot reached the exit region (the run stops there)
  kBackedOut,  ///< it was back in the back-out region first (the run stops there)
  kEnded,      ///< neither before the simulation ended (duration, stall, left the world, …)
};

/// Steps `sim` (set up and not yet ended) until the robot is in `exit`, is in `back_out` (when
/// given), or the simulation ends; the pose is looked at after each step. Traversed wins when a pose
/// is in both.
/// `after_step`, when given, is called after each step (here and in judge_run).
CorridorEnd run_corridor(Simulation& sim, const Region& exit, const std::optional<Region>& back_out,
                         const std::function<void(Simulation&)>& after_step = {});

/// Runs `sim` to its end as `start`'s judge says and gives the outcome: corridor traversed / refused
/// (run_corridor); goal reached_goal / stopped (the start's goal set on `sim`); via: the first of
/// the start's regions the robot is in (the start pose counts), then via_<region>, reached_goal (in
/// none) or stopped (goal not reached). A run that left the world is left_world whatever the judge.
ValidationOutcome judge_run(Simulation& sim, const ValidationStart& start, const std::function<void(Simulation&)>& after_step = {});

}  // namespace fuselab
