#pragma once
/// \file A monotonic stopwatch (std::chrono::steady_clock) for measurements such as the benchmarks'.
/// Nothing a simulation computes may depend on it (docs/architecture.md: no wall clock in a run).
#include <chrono>

namespace fuselab {

/// Seconds of wall time since it was started (constructed or restarted).
class Stopwatch {
 public:
  using Clock = std::chrono::steady_clock;

  Stopwatch() : t0_(Clock::now()) {}
  /// Seconds since the start (unit: s).
  double seconds() const { return std::chrono::duration<double>(Clock::now() - t0_).count(); }
  /// Starts again from now.
  void restart() { t0_ = Clock::now(); }
  /// Seconds since the start, and starts again: the time of one part of a sequence (unit: s).
  double lap() {
    const Clock::time_point now = Clock::now();
    const double s = std::chrono::duration<double>(now - t0_).count();
    t0_ = now;
    return s;
  }

 private:
  Clock::time_point t0_;
};

}  // namespace fuselab
