#pragma once
/// \file The process around a run: how a failure becomes an exit code and one line, where the run is
/// (for the message printed on SIGINT/SIGTERM), and the worker processes a signal is passed on to.
/// The state here is the process's own (one per process, async-signal-safe), not the simulation's.
#include <exception>
#include <string>

namespace fuselab {

/// A failure that was already reported on stderr (one line, by a worker process): exit with `code`.
struct ReportedFailure {
  int code;
};

/// A failure as the command line reports it: exit code 2 and `fuselab: FILE:LINE: message` for bad
/// input (InputError), exit code 1 and `fuselab: run failed: message` for anything else.
struct FailureReport {
  int code = 1;
  std::string line;  ///< without the trailing newline
};
/// The report of the exception `failure` (an InputError, a RunError, any std::exception or other).
FailureReport report_failure(std::exception_ptr failure);

/// Installs the SIGINT/SIGTERM handler: it passes the signal on to the registered workers, removes
/// the registered temporary files (core/files.h), and, unless this is a worker process, prints
/// `fuselab: interrupted (SIGINT) while STAGE; no partial output file was left`; then exits 128 + sig.
void install_signal_handlers();

/// Marks where the run is, for the message printed on a signal (copied: `stage` may be temporary).
void set_stage(const char* stage);
/// The stage last set ("starting" before any).
const char* current_stage();

/// Worker processes that a signal to this process must also stop (at most 256).
void add_worker(int pid);
void clear_workers();
/// This process is a worker: on a signal it removes its temporaries and exits silently (its parent
/// reports the interruption).
void set_worker_process();

}  // namespace fuselab
