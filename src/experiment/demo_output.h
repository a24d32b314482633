#pragma once
/// \file The folder of one demonstration, as `fuselab demo` writes it and `fuselab teach` writes each
/// try: recording.csv/json, joystick.csv/json, perception.csv/json, trajectory.csv, outcome.json (with
/// every method's `learned` weights) and snapshot.png (docs/formats.md).
#include <nlohmann/json.hpp>
#include <string>

#include "experiment/runner.h"

namespace fuselab {

/// trajectory.csv text (`t_s,x_m,y_m,yaw_rad,v_mps,omega_radps`) from a recording's pose and measured
/// speed columns; `name` names the recording in an error.
std::string trajectory_from_recording(const std::string& recording_csv, const std::string& name);

/// outcome.json of a demonstration: its Outcome (with `end`), `arrived`, `provenance` and `learned`
/// ({method: learn --json object}).
nlohmann::json demonstration_outcome_json(const LoadedExperiment& x, const DemoResult& r);

/// Writes every file of demonstration `r` into `dir` (which must exist), each whole (write_file_atomic);
/// `outcome` is outcome.json's content (demonstration_outcome_json, perhaps with more keys). The
/// snapshot is written when `r` has one. Throws RunError on I/O failure.
void write_demonstration(const std::string& dir, const LoadedExperiment& x, const DemoResult& r, const nlohmann::json& outcome);

}  // namespace fuselab
