#pragma once
/// \file `fuselab bench --paper`: the time of `fuselab paper --reps R --jobs J` as a user runs it,
/// and where it goes (the run's --timings file: each part's time summed over its processes).
#include <nlohmann/json.hpp>

namespace fuselab::app {

/// Runs this binary's `paper --reps reps --jobs jobs` into a temporary folder (removed after) and
/// returns {"reps", "jobs", "wall_s", "process_s": {part: s}, "process_total_s"}. Throws RunError when
/// the run fails.
nlohmann::json paper_timing(int reps, int jobs);

}  // namespace fuselab::app
