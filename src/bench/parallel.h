#pragma once
/// \file The parallel figure of `fuselab bench --scaling`: `jobs` demonstration-like runs at once,
/// one per worker process, as `fuselab paper --jobs` runs its units (threads would share the
/// process-wide lock around Bullet's Dantzig solve, world.cpp).
#include <nlohmann/json.hpp>

#include "bench/demo_run.h"

namespace fuselab::bench {

/// Runs `jobs` copies of `spec` at once on the worker pool (parallel/worker_pool.h) that `paper --jobs`
/// uses: this process and jobs − 1 forked, each leaving its simulated seconds in shared memory; returns
/// simulated seconds per wall second, all together. A failed run fails it: the pool's one line on
/// stderr and ReportedFailure, or RunError.
double pool_throughput(const RunSpec& spec, int jobs);

struct ParallelFigures {
  int jobs = 0;
  double sim_s_per_wall_s = 0.0;  ///< median over the repetitions
};

/// `reps` repetitions of pool_throughput(spec, jobs).
ParallelFigures measure_parallel(const RunSpec& spec, int jobs, int reps);

/// {"sim_s_per_wall_s"}.
nlohmann::json to_json(const ParallelFigures& f);

}  // namespace fuselab::bench
