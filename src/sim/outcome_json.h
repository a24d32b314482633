#pragma once
/// \file The one JSON form of a run's Outcome, and trajectory.csv's text (sim/simulation.h): outcome.json of `fuselab drive` and
/// `fuselab demo`, and the "outcome" of every run in an experiment's unit files (docs/formats.md).
#include <nlohmann/json.hpp>

#include "sim/simulation.h"

namespace fuselab {

/// Whether to_json(Outcome) writes why the run ended.
enum class OutcomeEnd { kWith, kWithout };

/// {"reached_goal", "stalled", "final": {"x_m", "y_m", "yaw_rad"}, "distance_m", "duration_s",
/// "collisions", "min_clearance_m"} and, with OutcomeEnd::kWith, "end" (end_reason_name). The unit
/// files of an experiment leave "end" out: a validation's observed outcome says how its run ended.
nlohmann::json to_json(const Outcome& o, OutcomeEnd end = OutcomeEnd::kWith);

/// trajectory.csv's text (docs/formats.md): t_s, x_m, y_m, yaw_rad, v_mps, omega_radps, a row a sample.
std::string trajectory_csv(const std::vector<TrajectorySample>& t);

}  // namespace fuselab
