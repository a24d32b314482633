// The worker-process pool with fake tasks: each task runs once, in several processes; the first
// failure wins with its exit code and one line; a worker killed by a signal fails the run; a task can
// wait for another's result through shared memory.
#include "parallel/worker_pool.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <new>
#include <sched.h>

#include "core/error.h"
#include "core/process.h"

namespace fuselab {
namespace {

// n lock-free counters in shared memory.
struct Counters {
  explicit Counters(std::size_t n) : mem(n * sizeof(std::atomic<int>)), n(n) {
    for (std::size_t i = 0; i < n; ++i) new (&at(i)) std::atomic<int>(0);
  }
  std::atomic<int>& at(std::size_t i) { return reinterpret_cast<std::atomic<int>*>(mem.data())[i]; }
  SharedMemory mem;
  std::size_t n;
};

TEST(SharedMemory, IsZeroFilledAndSeenByAForkedChild) {
  SharedMemory m(4096);
  ASSERT_EQ(m.size(), 4096u);
  for (std::size_t i = 0; i < m.size(); ++i) ASSERT_EQ(m.data()[i], 0) << i;
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    m.data()[100] = 42;
    ::_exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_EQ(m.data()[100], 42);
}

TEST(WorkerPool, EveryTaskRunsExactlyOnceOnThreeProcesses) {
  constexpr std::size_t kTasks = 200;
  Counters runs(kTasks), by_child(1);
  const pid_t parent = ::getpid();
  const PoolOutcome out = run_in_processes(kTasks, 3, [&](std::size_t i, const StopQuery&) {
    runs.at(i).fetch_add(1);
    if (::getpid() != parent) by_child.at(0).fetch_add(1);
    return true;
  });
  EXPECT_TRUE(out.all_done);
  EXPECT_EQ(out.code, 0);
  EXPECT_TRUE(out.line.empty());
  EXPECT_TRUE(out.killed.empty());
  for (std::size_t i = 0; i < kTasks; ++i) EXPECT_EQ(runs.at(i).load(), 1) << "task " << i;
  EXPECT_NO_THROW(out.throw_if_failed());
  EXPECT_LE(by_child.at(0).load(), static_cast<int>(kTasks));
}

TEST(WorkerPool, OneJobRunsEveryTaskInThisProcessInOrder) {
  std::vector<std::size_t> order;  // not shared: only this process can fill it
  const pid_t parent = ::getpid();
  const PoolOutcome out = run_in_processes(5, 1, [&](std::size_t i, const StopQuery&) {
    EXPECT_EQ(::getpid(), parent);
    order.push_back(i);
    return true;
  });
  EXPECT_TRUE(out.all_done);
  EXPECT_EQ(order, (std::vector<std::size_t>{0, 1, 2, 3, 4}));
}

TEST(WorkerPool, TheFirstFailureWinsWithItsCodeAndOneLine) {
  const PoolOutcome out = run_in_processes(50, 2, [&](std::size_t i, const StopQuery&) {
    if (i == 7) throw InputError("scenario.yaml", 4, "bad weight");
    return true;
  });
  EXPECT_FALSE(out.all_done);
  EXPECT_EQ(out.code, 2);
  EXPECT_EQ(out.line, "fuselab: scenario.yaml:4: bad weight");
  testing::internal::CaptureStderr();
  try {
    out.throw_if_failed();
    ADD_FAILURE() << "no throw";
  } catch (const ReportedFailure& f) {
    EXPECT_EQ(f.code, 2);
  }
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "fuselab: scenario.yaml:4: bad weight\n");
}

TEST(WorkerPool, OfSeveralFailuresExactlyOneIsReported) {
  const PoolOutcome out = run_in_processes(40, 3, [&](std::size_t i, const StopQuery&) {
    if (i % 2 == 1) throw RunError("task " + std::to_string(i) + " failed");
    return true;
  });
  EXPECT_FALSE(out.all_done);
  EXPECT_EQ(out.code, 1);
  ASSERT_EQ(out.line.rfind("fuselab: run failed: task ", 0), 0u) << out.line;
  EXPECT_EQ(out.line.find('\n'), std::string::npos);
  EXPECT_EQ(out.line.find("failed", 27), out.line.size() - 6) << "one message, not two: " << out.line;
}

TEST(WorkerPool, AWorkerKilledByASignalFailsTheRun) {
  const pid_t parent = ::getpid();
  const PoolOutcome out = run_in_processes(2, 2, [&](std::size_t, const StopQuery& stop) {
    if (::getpid() != parent) ::raise(SIGKILL);
    while (!stop()) sched_yield();  // this process waits until it sees the worker gone
    return false;
  });
  EXPECT_FALSE(out.all_done);
  EXPECT_EQ(out.code, 1);
  ASSERT_EQ(out.killed.size(), 1u);
  EXPECT_EQ(out.line, "fuselab: run failed: worker process " + std::to_string(out.killed[0]) + " ended by signal 9 (Killed)");
}

TEST(WorkerPool, ATaskWaitsForAnotherTasksResultThroughSharedMemory) {
  // task 0 produces 6 numbers; tasks 1..6 each wait for them and square their own
  Counters ready(1), value(7), result(7);
  const PoolOutcome out = run_in_processes(7, 2, [&](std::size_t i, const StopQuery& stop) {
    if (i == 0) {
      for (int k = 1; k <= 6; ++k) value.at(static_cast<std::size_t>(k)).store(k + 10);
      ready.at(0).store(1, std::memory_order_release);
      return true;
    }
    while (ready.at(0).load(std::memory_order_acquire) == 0)
      if (stop()) return false;
    const int v = value.at(i).load();
    result.at(i).store(v * v);
    return true;
  });
  ASSERT_TRUE(out.all_done) << out.line;
  for (std::size_t i = 1; i <= 6; ++i) EXPECT_EQ(result.at(i).load(), (static_cast<int>(i) + 10) * (static_cast<int>(i) + 10));
}

TEST(WorkerPool, HooksRunInTheirProcessesAndCountEveryTask) {
  Counters started(4), finished(4), done_seen(1);
  std::vector<std::size_t> progress_here;
  PoolHooks hooks;
  hooks.worker_started = [&](int k) { started.at(static_cast<std::size_t>(k)).fetch_add(1); };
  hooks.worker_finished = [&](int k) { finished.at(static_cast<std::size_t>(k)).fetch_add(1); };
  hooks.task_done = [&](std::size_t done, std::size_t total) {
    EXPECT_EQ(total, 30u);
    EXPECT_GE(done, 1u);
    EXPECT_LE(done, 30u);
    done_seen.at(0).fetch_add(1);
  };
  const PoolOutcome out = run_in_processes(30, 4, [](std::size_t, const StopQuery&) { return true; }, hooks);
  ASSERT_TRUE(out.all_done);
  EXPECT_EQ(done_seen.at(0).load(), 30);  // once per task, in whichever process ran it
  for (std::size_t k = 0; k < 3; ++k) {   // 3 forked workers (k = 0, 1, 2); this process is the 4th job
    EXPECT_EQ(started.at(k).load(), 1) << k;
    EXPECT_EQ(finished.at(k).load(), 1) << k;
  }
  EXPECT_EQ(started.at(3).load(), 0);
}

TEST(WorkerPool, ATaskThatGivesUpWithoutAFailureLeavesTheRunUndone) {
  const PoolOutcome out = run_in_processes(3, 1, [](std::size_t i, const StopQuery&) { return i != 1; });
  EXPECT_FALSE(out.all_done);
  EXPECT_EQ(out.code, 0);
  EXPECT_THROW(out.throw_if_failed(), RunError);
}

}  // namespace
}  // namespace fuselab
