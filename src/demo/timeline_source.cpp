#include "demo/timeline_source.h"

#include <algorithm>
#include <cmath>

#include "core/csv.h"
#include "core/error.h"
#include "core/files.h"
#include "core/format.h"

namespace fuselab {
namespace {

// Checks one row; `file`/`line` locate it for messages.
void check_row(const TimedAxes& r, const TimedAxes* prev, const std::string& file, int line) {
  auto fmt = [](double v) { return format_double(v); };
  if (!std::isfinite(r.t_s) || !std::isfinite(r.axes.axis_lin) || !std::isfinite(r.axes.axis_ang))
    throw InputError(file, line, "t_s, axis_lin and axis_ang must be finite numbers");
  if (r.t_s < 0.0) throw InputError(file, line, "t_s " + fmt(r.t_s) + " is negative");
  if (prev && !(r.t_s > prev->t_s))
    throw InputError(file, line, "t_s " + fmt(r.t_s) + " is not after the previous row's " + fmt(prev->t_s) +
                                     ": rows must be in increasing time order");
  if (r.axes.axis_lin < -1.0 || r.axes.axis_lin > 1.0)
    throw InputError(file, line, "axis_lin " + fmt(r.axes.axis_lin) + " is outside [-1, 1]");
  if (r.axes.axis_ang < -1.0 || r.axes.axis_ang > 1.0)
    throw InputError(file, line, "axis_ang " + fmt(r.axes.axis_ang) + " is outside [-1, 1]");
}

std::vector<TimedAxes> checked(std::vector<TimedAxes> rows, const std::string& source) {
  if (rows.empty()) throw InputError(source, 0, "no rows: a timeline needs at least one t_s,axis_lin,axis_ang row");
  for (std::size_t i = 0; i < rows.size(); ++i) check_row(rows[i], i ? &rows[i - 1] : nullptr, source, 0);
  return rows;
}

}  // namespace

TimelineSource::TimelineSource(std::vector<TimedAxes> rows, const std::string& source)
    : rows_(checked(std::move(rows), source)) {}

std::vector<TimedAxes> TimelineSource::parse_rows(const CsvTable& table) {
  const int c_t = table.require_column("t_s");
  const int c_lin = table.require_column("axis_lin");
  const int c_ang = table.require_column("axis_ang");
  if (table.rows.empty())
    throw InputError(table.file, 0, "no rows: a timeline needs at least one t_s,axis_lin,axis_ang row");
  std::vector<TimedAxes> rows;
  rows.reserve(table.rows.size());
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    TimedAxes r;
    r.t_s = table.number(i, c_t);  // non-numbers, NaN and Inf throw with the line here
    r.axes.axis_lin = table.number(i, c_lin);
    r.axes.axis_ang = table.number(i, c_ang);
    check_row(r, rows.empty() ? nullptr : &rows.back(), table.file, table.row_lines[i]);
    rows.push_back(r);
  }
  return rows;
}

TimelineSource TimelineSource::from_csv_text(const std::string& text, const std::string& file) {
  return TimelineSource(parse_rows(parse_csv(text, file)), file);
}

TimelineSource TimelineSource::from_csv(const std::string& path) { return from_csv_text(read_file(path), path); }

StickAxes TimelineSource::next(const DriveState& state) {
  const double t = state.time_s + kTimeEpsilon_s;
  while (cursor_ < rows_.size() && rows_[cursor_].t_s <= t) ++cursor_;
  if (cursor_ == rows_.size()) finished_ = true;
  return cursor_ == 0 ? StickAxes{} : rows_[cursor_ - 1].axes;
}

StickAxes TimelineSource::at(double t_s) const {
  const double t = t_s + kTimeEpsilon_s;
  const auto it = std::upper_bound(rows_.begin(), rows_.end(), t,
                                   [](double tt, const TimedAxes& r) { return tt < r.t_s; });
  return it == rows_.begin() ? StickAxes{} : std::prev(it)->axes;
}

std::vector<TimedAxes> ReplaySource::replay_rows(const std::string& text, const std::string& file, double period_s) {
  if (!(period_s > 0.0) || !std::isfinite(period_s))
    throw InputError(file, 0, "control period must be > 0 to replay, got " + format_double(period_s));
  const CsvTable table = parse_csv(text, file);
  std::vector<TimedAxes> rows = parse_rows(table);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const double gap = rows[i].t_s - rows[i - 1].t_s;
    if (std::fabs(gap - period_s) > kPeriodTolerance * period_s)
      throw InputError(file, table.row_lines[i],
                       "t_s " + format_double(rows[i].t_s) + " is " + format_double(gap) +
                           " s after the previous row, the control period is " + format_double(period_s) +
                           " s: a joystick log replays exactly only at the control period it was recorded at");
  }
  return rows;
}

ReplaySource::ReplaySource(const std::string& path, double control_period_s)
    : TimelineSource(replay_rows(read_file(path), path, control_period_s), path) {}

ReplaySource::ReplaySource(const std::string& text, const std::string& file, double control_period_s)
    : TimelineSource(replay_rows(text, file, control_period_s), file) {}

}  // namespace fuselab
