#include "demo/joystick_log.h"

#include "core/csv.h"
#include "core/files.h"

namespace fuselab {

std::string format_joystick_csv(const std::vector<TimedAxes>& rows) {
  CsvWriter csv{"t_s", "axis_lin", "axis_ang"};
  csv.reserve(rows.size() * 40);
  for (const TimedAxes& r : rows) {
    csv.cell(r.t_s).cell(r.axes.axis_lin).cell(r.axes.axis_ang);
    csv.end_row();
  }
  return csv.str();
}

void JoystickLog::write(const std::filesystem::path& path) const { write_file_atomic(path, to_csv()); }

}  // namespace fuselab
