#pragma once
/// \file The verdict of `fuselab bench` on its own figures: a benchmark whose runs disagree measured
/// a broken build, and its timings mean nothing. The bench prints (or writes) every figure first and
/// then, when this lists any, exits 1 with one line naming them (bench_verdict_line).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace fuselab {

/// One figure of a bench summary that says the run is broken, and why.
struct BrokenFigure {
  std::string figure;  ///< the summary's key, e.g. "run_repeats_identical"
  std::string why;     ///< "is false: two runs of the same inputs gave different states"
};

/// The figures of `summary` (the JSON `fuselab bench --json` prints) that say the run is broken, in
/// this order: `run_repeats_identical` (every repetition of the run ended in the same state) and
/// `camera_run_same_state_as_camera_off` (the camera did not move the robot), each when it is false,
/// missing or not a boolean. Empty for a healthy run.
std::vector<BrokenFigure> broken_figures(const nlohmann::json& summary);

/// The one line the bench prints for `broken` (not empty):
/// `bench: run_repeats_identical is false: two runs …; camera_run_same_state_as_camera_off is false: …`.
std::string bench_verdict_line(const std::vector<BrokenFigure>& broken);

}  // namespace fuselab
