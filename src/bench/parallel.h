#pragma once
/// \file The parallel figure of `fuselab bench --scaling`: `jobs` demonstration-like runs at once,
/// one per worker process, as `fuselab paper --jobs` runs its units (threads would share the
/// process-wide lock around Bullet's Dantzig solve, world.cpp).
#include <nlohmann/json.hpp>

#include "bench/demo_run.h"

namespace fuselab::bench {

/// Runs `jobs` copies of `spec` at once, each in a forked worker process that sends its simulated
/// seconds back through a pipe; returns simulated seconds per wall second, all together. Throws
/// RunError when a worker cannot be started or fails. (The one place the figure starts processes.)
double fork_throughput(const RunSpec& spec, int jobs);

struct ParallelFigures {
  int jobs = 0;
  double sim_s_per_wall_s = 0.0;  ///< median over the repetitions
};

/// `reps` repetitions of fork_throughput(spec, jobs).
ParallelFigures measure_parallel(const RunSpec& spec, int jobs, int reps);

/// {"sim_s_per_wall_s"}.
nlohmann::json to_json(const ParallelFigures& f);

}  // namespace fuselab::bench
