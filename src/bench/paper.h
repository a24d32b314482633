#pragma once
/// \file `fuselab bench --paper`: the time of `fuselab paper --reps R --jobs J` as a user runs it,
/// and where it goes (the run's --timings file: each part's time summed over its processes).
#include <map>
#include <string>

#include <nlohmann/json.hpp>

namespace fuselab::bench {

/// Simulated time of some of the paper's runs, read from its unit files.
struct SimulatedRuns {
  int runs = 0;
  int stalled = 0;     ///< of them, runs ended by the stall rule (robot config `outcome`)
  double sim_s = 0.0;  ///< simulated seconds, summed (unit: s)
};

struct PaperFigures {
  int reps = 0, jobs = 0;
  double wall_s = 0.0;                     ///< the paper's own wall time (its --timings file)
  std::map<std::string, double> process_s;  ///< {part: seconds summed over the run's processes}
  double process_total_s = 0.0;            ///< the sum of process_s
  /// {part: {outcome: runs}} of the parts that simulate, named as in process_s: "demonstrations"
  /// (outcome "arrived" or "not_arrived"), "validation" and "generalization" (the observed outcome),
  /// "diagnostics" (the reproduction's rollouts, outcome "rollout").
  std::map<std::string, std::map<std::string, SimulatedRuns>> simulated;
};

/// Adds every unit file of `fuselab paper`'s output folder `paper_dir` (its units/*.json, read by
/// read_units) to f.simulated. Throws RunError on a file that is not a unit file.
void read_simulated(const std::string& paper_dir, PaperFigures& f);

/// Runs `fuselab_exe paper --reps reps --jobs jobs` (the fuselab binary; "/proc/self/exe" from the
/// fuselab command itself) into a temporary folder, removed after. Throws RunError when the run fails.
PaperFigures measure_paper(const std::string& fuselab_exe, int reps, int jobs);

/// {"reps", "jobs", "wall_s", "process_s": {part: s}, "process_total_s", "simulated": {part: {"runs",
/// "sim_s", "stalled", "process_ms_per_sim_s", "by_outcome": {outcome: {"runs", "sim_s", "stalled"}}}}}.
nlohmann::json to_json(const PaperFigures& f);

}  // namespace fuselab::bench
