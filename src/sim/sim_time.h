#pragma once
/// \file The step loop's tolerance on simulated time.

namespace fuselab {

/// Simulated time is a sum of physics steps, so it lands on a sensor period, the stall window or the
/// run's duration only up to rounding: the step loop compares times with this much slack — a sensor
/// is due, the stall window is full and the duration is reached kTimeTolerance_s early (unit: s).
inline constexpr double kTimeTolerance_s = 1e-9;

}  // namespace fuselab
