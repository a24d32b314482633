#pragma once
/// \file The joystick log `joystick.csv` (`t_s,axis_lin,axis_ang`, one row per control tick), written
/// beside a recording; ReplaySource (demo/timeline_source.h) plays it back.
#include <filesystem>
#include <string>
#include <vector>

#include "demo/timeline_source.h"

namespace fuselab {

/// Formats rows as joystick.csv text: the header, then one row each, numbers in shortest round-trip
/// form (reading them back gives the same doubles).
std::string format_joystick_csv(const std::vector<TimedAxes>& rows);

/// Collects the stick of every control tick and writes joystick.csv.
class JoystickLog {
 public:
  /// Appends the axes used at tick time t_s (unit: s); ticks must come in time order.
  void add(double t_s, const StickAxes& axes) { rows_.push_back({t_s, axes}); }
  /// The rows so far.
  const std::vector<TimedAxes>& rows() const { return rows_; }
  /// The log as CSV text (format_joystick_csv).
  std::string to_csv() const { return format_joystick_csv(rows_); }
  /// Writes the log whole (temporary file, then rename); throws RunError on I/O failure.
  void write(const std::filesystem::path& path) const;

 private:
  std::vector<TimedAxes> rows_;
};

}  // namespace fuselab
