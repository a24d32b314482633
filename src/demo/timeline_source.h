#pragma once
/// \file Timed stick positions from a CSV file `t_s,axis_lin,axis_ang`, held between rows; and the replay
/// of a recorded joystick.csv (the same format, one row per control tick).
#include <string>
#include <vector>

#include "demo/joystick_source.h"

namespace fuselab {

struct CsvTable;

/// A stick position from a given time on.
struct TimedAxes {
  double t_s = 0.0;  ///< time from which these axes hold (unit: s)
  StickAxes axes;    ///< stick positions, each in [−1, 1]
};

/// Plays timed stick positions: at time t the row with the largest t_s ≤ t holds (step-held); before
/// the first row the stick is centred. Times are compared with a tolerance of kTimeEpsilon_s so that a
/// tick time computed another way (n·dt or a running sum) still picks its own row.
class TimelineSource : public JoystickSource {
 public:
  /// Tolerance of the time comparison (unit: s).
  static constexpr double kTimeEpsilon_s = 1e-9;

  /// \param rows strictly increasing t_s ≥ 0, axes finite in [−1, 1]; throws InputError(`source`, 0, ...) otherwise
  explicit TimelineSource(std::vector<TimedAxes> rows, const std::string& source = "timeline");
  /// Parses CSV text with the columns t_s, axis_lin, axis_ang (others are ignored). Throws InputError
  /// with the file and line for a missing column, a row out of time order, an axis outside [−1, 1], a
  /// NaN or any other non-number, or a file without rows.
  static TimelineSource from_csv_text(const std::string& text, const std::string& file);
  /// Reads and parses a CSV file (see from_csv_text).
  static TimelineSource from_csv(const std::string& path);

  /// The axes holding at state.time_s (times must not go backwards between calls).
  StickAxes next(const DriveState& state) override;
  /// True once a call to next() has reached the last row's time.
  bool finished() const override { return finished_; }

  /// The axes holding at t_s (no state).
  StickAxes at(double t_s) const;
  /// The rows, in time order.
  const std::vector<TimedAxes>& rows() const { return rows_; }
  /// The last row's time (unit: s).
  double end_time_s() const { return rows_.back().t_s; }

 protected:
  static std::vector<TimedAxes> parse_rows(const CsvTable& table);

 private:
  std::vector<TimedAxes> rows_;
  std::size_t cursor_ = 0;  // rows_[0, cursor_) have started
  bool finished_ = false;
};

/// Replay of a recorded joystick log: a TimelineSource that also checks that the rows are one control
/// period apart, so that each tick of the step loop gets exactly the recorded axes of its tick.
class ReplaySource : public TimelineSource {
 public:
  /// Tolerance on the spacing of the rows relative to the control period (unit: fraction).
  static constexpr double kPeriodTolerance = 1e-6;

  /// Reads `path`; throws InputError(path, line, ...) as TimelineSource does, and where two rows are not
  /// control_period_s apart (the log was recorded at another control period: replay would not be exact).
  ReplaySource(const std::string& path, double control_period_s);
  /// The same from CSV text (`file` names it in messages).
  ReplaySource(const std::string& text, const std::string& file, double control_period_s);

 private:
  static std::vector<TimedAxes> replay_rows(const std::string& text, const std::string& file, double period_s);
};

}  // namespace fuselab
