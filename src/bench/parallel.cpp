#include "bench/parallel.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/stats.h"
#include "core/stopwatch.h"

namespace fuselab::bench {

double fork_throughput(const RunSpec& spec, int jobs) {
  std::fflush(nullptr);
  const Stopwatch clock;
  std::vector<std::pair<pid_t, int>> workers;  // pid, read end of its pipe
  for (int j = 0; j < jobs; ++j) {
    int fd[2];
    if (::pipe(fd) != 0) throw RunError(std::string("bench: cannot make a pipe: ") + std::strerror(errno));
    const pid_t pid = ::fork();
    if (pid < 0) throw RunError(std::string("bench: cannot start a worker process: ") + std::strerror(errno));
    if (pid == 0) {
      ::close(fd[0]);
      double sim_s = -1.0;
      try {
        sim_s = demo_run(spec, nullptr).sim_s;
      } catch (...) {
      }
      const ssize_t n = ::write(fd[1], &sim_s, sizeof sim_s);
      ::_exit(n == static_cast<ssize_t>(sizeof sim_s) && sim_s >= 0.0 ? 0 : 1);
    }
    ::close(fd[1]);
    workers.emplace_back(pid, fd[0]);
  }
  double sim = 0.0;
  bool ok = true;
  for (const auto& [pid, fd] : workers) {
    double sim_s = -1.0;
    ok = ok && ::read(fd, &sim_s, sizeof sim_s) == static_cast<ssize_t>(sizeof sim_s) && sim_s >= 0.0;
    ::close(fd);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    ok = ok && WIFEXITED(status) && WEXITSTATUS(status) == 0;
    sim += sim_s;
  }
  const double wall = clock.seconds();
  if (!ok) throw RunError("bench: a parallel run's worker process failed");
  return sim / wall;
}

ParallelFigures measure_parallel(const RunSpec& spec, int jobs, int reps) {
  std::vector<double> t;
  for (int k = 0; k < reps; ++k) t.push_back(fork_throughput(spec, jobs));
  ParallelFigures f;
  f.jobs = jobs;
  f.sim_s_per_wall_s = median(t);
  return f;
}

nlohmann::json to_json(const ParallelFigures& f) { return {{"sim_s_per_wall_s", f.sim_s_per_wall_s}}; }

}  // namespace fuselab::bench
