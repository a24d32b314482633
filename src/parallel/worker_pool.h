#pragma once
/// \file Numbered tasks run on several processes: this one and `jobs - 1` it forks, each taking the
/// next task from one shared counter. Processes, not threads: Bullet keeps solver state in globals
/// (the Dantzig LCP's failure flag), which threads would have to share behind a lock.
///
/// The first failure wins: an exception in any process's task, or a worker ended by a signal it was not
/// sent, stops the others (SIGTERM) and is the one line the run reports, with its exit code
/// (core/process.h's report_failure). The pool knows nothing of what its tasks do; they talk to each
/// other through SharedMemory made before the run.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace fuselab {

/// An anonymous shared mapping, zero-filled: made before run_in_processes forks, every process of the
/// run reads and writes the same bytes. Use lock-free std::atomic for what several processes change.
class SharedMemory {
 public:
  /// Throws RunError when the mapping cannot be made.
  explicit SharedMemory(std::size_t bytes);
  ~SharedMemory();
  SharedMemory(const SharedMemory&) = delete;
  SharedMemory& operator=(const SharedMemory&) = delete;

  unsigned char* data() const { return data_; }
  std::size_t size() const { return size_; }

 private:
  unsigned char* data_ = nullptr;
  std::size_t size_ = 0;
};

/// Asked by a task while it waits for another task's result: true when the run is failing and the
/// wait should end.
using StopQuery = std::function<bool()>;
/// Runs task `index`. Returns false to stop its process quietly (the failure it waited on is reported
/// by the task that had it); throws on failure.
using PoolTask = std::function<bool(std::size_t index, const StopQuery& stop)>;

/// Optional callbacks around the tasks.
struct PoolHooks {
  /// In forked worker k (0 ≤ k < jobs − 1), before its first task.
  std::function<void(int k)> worker_started;
  /// In forked worker k, after its last task, just before it exits.
  std::function<void(int k)> worker_finished;
  /// After each task that returned true, in the process that ran it: (tasks done so far, all tasks).
  std::function<void(std::size_t done, std::size_t total)> task_done;
};

/// How a run of the pool ended.
struct PoolOutcome {
  bool all_done = false;    ///< every task ran and returned true, and no process failed
  int code = 0;             ///< the first failure's exit code (0: none was reported)
  std::string line;         ///< its one line, e.g. `fuselab: run failed: …`
  std::vector<int> killed;  ///< workers ended by a signal: their temporary files are the caller's to remove

  /// Nothing when all_done; else prints `line` on stderr and throws ReportedFailure{code}, or throws
  /// RunError when no process reported why.
  void throw_if_failed() const;
};

/// Runs tasks 0 … count − 1 on `jobs` processes (jobs ≥ 1; with 1, all in this one, no fork). Each task
/// runs exactly once, unless the run fails. Throws RunError when a worker cannot be started (those
/// started are stopped first).
PoolOutcome run_in_processes(std::size_t count, int jobs, const PoolTask& task, const PoolHooks& hooks = {});

}  // namespace fuselab
