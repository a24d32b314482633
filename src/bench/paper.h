#pragma once
/// \file `fuselab bench --paper`: the time of `fuselab paper --reps R --jobs J` as a user runs it,
/// and where it goes (the run's --timings file: each part's time summed over its processes).
#include <map>
#include <string>

#include <nlohmann/json.hpp>

namespace fuselab::bench {

struct PaperFigures {
  int reps = 0, jobs = 0;
  double wall_s = 0.0;                     ///< the paper's own wall time (its --timings file)
  std::map<std::string, double> process_s;  ///< {part: seconds summed over the run's processes}
  double process_total_s = 0.0;            ///< the sum of process_s
};

/// Runs `fuselab_exe paper --reps reps --jobs jobs` (the fuselab binary; "/proc/self/exe" from the
/// fuselab command itself) into a temporary folder, removed after. Throws RunError when the run fails.
PaperFigures measure_paper(const std::string& fuselab_exe, int reps, int jobs);

/// {"reps", "jobs", "wall_s", "process_s": {part: s}, "process_total_s"}.
nlohmann::json to_json(const PaperFigures& f);

}  // namespace fuselab::bench
