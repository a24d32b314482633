#include "core/process.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstring>

#include "core/error.h"
#include "core/files.h"

namespace fuselab {
namespace {

// Read by the signal handler: lock-free atomics and fixed buffers only.
std::atomic<const char*> g_stage{"starting"};
constexpr int kMaxWorkers = 256;
std::atomic<int> g_workers[kMaxWorkers];
std::atomic<bool> g_quiet{false};  // a worker process: the parent reports the interruption
char g_stage_text[2][256];
std::atomic<int> g_stage_slot{0};

void on_signal(int sig) {
  for (auto& w : g_workers)
    if (const int pid = w.load(); pid > 0) ::kill(pid, sig);
  remove_registered_temp_files();
  if (g_quiet.load()) _exit(128 + sig);
  const char* stage = g_stage.load();
  const char* head = sig == SIGINT ? "fuselab: interrupted (SIGINT) while " : "fuselab: terminated (SIGTERM) while ";
  ssize_t r = ::write(2, head, std::strlen(head));
  r = ::write(2, stage, std::strlen(stage));
  r = ::write(2, "; no partial output file was left\n", 34);
  (void)r;
  _exit(128 + sig);
}

}  // namespace

FailureReport report_failure(std::exception_ptr failure) {
  try {
    std::rethrow_exception(failure);
  } catch (const InputError& e) {
    return {2, std::string("fuselab: ") + e.what()};
  } catch (const std::exception& e) {
    return {1, std::string("fuselab: run failed: ") + e.what()};
  } catch (...) {
    return {1, "fuselab: run failed: unknown error"};
  }
}

void install_signal_handlers() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

void set_stage(const char* stage) {
  // copied into one of two fixed buffers, so the signal handler never reads freed memory
  const int slot = 1 - g_stage_slot.load();
  std::strncpy(g_stage_text[slot], stage, sizeof g_stage_text[slot] - 1);
  g_stage_text[slot][sizeof g_stage_text[slot] - 1] = '\0';
  g_stage.store(g_stage_text[slot]);
  g_stage_slot.store(slot);
}

const char* current_stage() { return g_stage.load(); }

void set_worker_process() { g_quiet.store(true); }

void add_worker(int pid) {
  for (auto& w : g_workers) {
    int expected = 0;
    if (w.compare_exchange_strong(expected, pid)) return;
  }
}

void clear_workers() {
  for (auto& w : g_workers) w.store(0);
}

}  // namespace fuselab
