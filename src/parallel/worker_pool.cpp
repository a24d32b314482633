#include "parallel/worker_pool.h"

#include <malloc.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <new>

#include "core/error.h"
#include "core/process.h"

namespace fuselab {

SharedMemory::SharedMemory(std::size_t bytes) : size_(std::max<std::size_t>(bytes, 1)) {
  void* mem = ::mmap(nullptr, size_, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (mem == MAP_FAILED) throw RunError(std::string("cannot share memory between workers: ") + std::strerror(errno));
  data_ = static_cast<unsigned char*>(mem);
}

SharedMemory::~SharedMemory() { ::munmap(data_, size_); }

void PoolOutcome::throw_if_failed() const {
  if (code != 0) {
    std::fprintf(stderr, "%s\n", line.c_str());
    throw ReportedFailure{code};
  }
  if (!all_done) throw RunError("a worker stopped before the run was done");
}

namespace {

// The queue every process takes tasks from, in shared memory.
struct Queue {
  std::atomic<std::size_t> next{0}, done{0};
  // The run's first failure, whichever process had it: claimed once (0 -> 1); `line` is complete once
  // `code` is non-zero.
  std::atomic<int> claimed{0}, code{0};
  char line[1024] = {};
  // True for the first caller only: that caller's failure is the one reported.
  bool claim(int exit_code, const std::string& text) {
    int expected = 0;
    if (!claimed.compare_exchange_strong(expected, 1)) return false;
    std::snprintf(line, sizeof line, "%s", text.c_str());
    code.store(exit_code, std::memory_order_release);
    return true;
  }
};
static_assert(std::atomic<std::size_t>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
              "the worker queue needs lock-free atomics");

int claim_failure(Queue& q, std::exception_ptr failure) {
  const FailureReport r = report_failure(failure);
  q.claim(r.code, r.line);
  return r.code;
}

}  // namespace

PoolOutcome run_in_processes(std::size_t count, int jobs, const PoolTask& task, const PoolHooks& hooks) {
  jobs = std::max(1, jobs);
  SharedMemory shared(sizeof(Queue));
  Queue& queue = *new (shared.data()) Queue;

  // Every process's loop: the next task from the queue until none is left, a task gives up, or `stop`.
  auto take_tasks = [&](const StopQuery& stop) {
    while (!stop()) {
      const std::size_t i = queue.next.fetch_add(1);
      if (i >= count) return;
      if (!task(i, stop)) return;
      const std::size_t done = queue.done.fetch_add(1) + 1;
      if (hooks.task_done) hooks.task_done(done, count);
    }
  };

  std::fflush(nullptr);
  // Give back to the kernel the heap that is free: a worker reusing it then gets fresh zeroed pages
  // instead of copies of the parent's (copy-on-write). paper --jobs 2: page faults 18.5 k -> 12 k
  // (docs/performance.md).
  malloc_trim(0);
  const pid_t parent = ::getpid();
  std::vector<pid_t> workers;
  for (int k = 0; k < jobs - 1; ++k) {
    const pid_t pid = ::fork();
    if (pid < 0) {
      const int err = errno;
      for (pid_t w : workers) ::kill(w, SIGTERM);
      for (pid_t w : workers) ::waitpid(w, nullptr, 0);
      clear_workers();
      throw RunError(std::string("cannot start a worker process: ") + std::strerror(err));
    }
    if (pid == 0) {
      clear_workers();  // a worker has none of its own
      set_worker_process();
      // Gone with the parent (it may be running a task this worker's task waits for); its SIGTERM
      // handler removes its half-written files. The parent may have died before the prctl.
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (::getppid() != parent) ::raise(SIGTERM);
      int code = 0;
      try {
        if (hooks.worker_started) hooks.worker_started(k);
        take_tasks([] { return false; });  // stopped by the parent's SIGTERM
        if (hooks.worker_finished) hooks.worker_finished(k);
      } catch (...) {
        code = claim_failure(queue, std::current_exception());
      }
      std::fflush(nullptr);
      ::_exit(code);
    }
    workers.push_back(pid);
    add_worker(pid);
  }

  // This process looks for a failure between its tasks and while a task waits; when it has no task
  // left, it waits for the others. A worker that exits non-zero or by a signal stops the rest.
  PoolOutcome out;
  bool failed = false;
  std::vector<pid_t> running = workers;
  auto stop_others = [&] {
    if (failed) return;
    failed = true;
    for (pid_t w : running) ::kill(w, SIGTERM);
  };
  auto reap = [&](bool block) {
    while (!running.empty()) {
      int status = 0;
      const pid_t pid = ::waitpid(-1, &status, block ? 0 : WNOHANG);
      if (pid == 0) return;
      if (pid < 0) {
        if (errno == EINTR) continue;
        return;
      }
      const auto it = std::find(running.begin(), running.end(), pid);
      if (it == running.end()) continue;
      running.erase(it);
      if (WIFEXITED(status) && WEXITSTATUS(status) == 0) continue;
      if (WIFSIGNALED(status)) {
        out.killed.push_back(pid);
        if (!failed)  // not one we stopped
          queue.claim(1, "fuselab: run failed: worker process " + std::to_string(pid) + " ended by signal " +
                             std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) + ")");
      }
      stop_others();
    }
  };
  try {
    take_tasks([&] {
      reap(false);
      return failed || queue.claimed.load() != 0;
    });
  } catch (...) {
    claim_failure(queue, std::current_exception());
  }
  if (queue.claimed.load() != 0) stop_others();
  reap(true);
  clear_workers();
  out.code = queue.code.load(std::memory_order_acquire);
  if (out.code != 0) out.line = queue.line;
  out.all_done = !failed && out.code == 0 && queue.done.load() == count;
  return out;
}

}  // namespace fuselab
