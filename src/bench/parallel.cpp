#include "bench/parallel.h"

#include <algorithm>
#include <vector>

#include "core/stats.h"
#include "core/stopwatch.h"
#include "parallel/worker_pool.h"

namespace fuselab::bench {

double pool_throughput(const RunSpec& spec, int jobs) {
  // `jobs` runs at once on the worker pool `fuselab paper --jobs` uses: this process and jobs - 1 forked.
  SharedMemory sims(sizeof(double) * static_cast<std::size_t>(std::max(1, jobs)));
  double* sim_s = reinterpret_cast<double*>(sims.data());
  const Stopwatch clock;
  const PoolOutcome out = run_in_processes(static_cast<std::size_t>(std::max(1, jobs)), jobs, [&](std::size_t i, const StopQuery&) {
    sim_s[i] = demo_run(spec, nullptr).sim_s;
    return true;
  });
  const double wall = clock.seconds();
  out.throw_if_failed();
  double sim = 0.0;
  for (int j = 0; j < std::max(1, jobs); ++j) sim += sim_s[j];
  return sim / wall;
}

ParallelFigures measure_parallel(const RunSpec& spec, int jobs, int reps) {
  std::vector<double> t;
  for (int k = 0; k < reps; ++k) t.push_back(pool_throughput(spec, jobs));
  ParallelFigures f;
  f.jobs = jobs;
  f.sim_s_per_wall_s = median(t);
  return f;
}

nlohmann::json to_json(const ParallelFigures& f) { return {{"sim_s_per_wall_s", f.sim_s_per_wall_s}}; }

}  // namespace fuselab::bench
