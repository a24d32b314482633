#include "demo/joystick_log.h"

#include "core/files.h"
#include "core/format.h"

namespace fuselab {

std::string format_joystick_csv(const std::vector<TimedAxes>& rows) {
  std::string out = "t_s,axis_lin,axis_ang\n";
  out.reserve(out.size() + rows.size() * 40);
  for (const TimedAxes& r : rows) {
    append_double(out, r.t_s);
    out += ',';
    append_double(out, r.axes.axis_lin);
    out += ',';
    append_double(out, r.axes.axis_ang);
    out += '\n';
  }
  return out;
}

void JoystickLog::write(const std::filesystem::path& path) const { write_file_atomic(path, to_csv()); }

}  // namespace fuselab
