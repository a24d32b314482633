#include "demo/teleop.h"

#include <cmath>

#include "core/error.h"
#include "core/format.h"
#include "core/yaml.h"

namespace fuselab {

TeleopConfig TeleopConfig::from_yaml(const YAML::Node& node, const std::string& file, const std::string& where) {
  TeleopConfig cfg;
  YamlMap m(node, file, where);
  m.get("v_max_mps", cfg.v_max_mps, 1e-6, 100.0);
  m.get_deg("omega_max_deg_s", cfg.omega_max_radps, 1e-6, 36000.0);
  m.finish();
  cfg.validate();
  return cfg;
}

void TeleopConfig::validate() const {
  if (!(v_max_mps > 0.0) || !std::isfinite(v_max_mps))
    throw InputError("teleop.v_max_mps: must be a finite number > 0, got " + format_double(v_max_mps));
  if (!(omega_max_radps > 0.0) || !std::isfinite(omega_max_radps))
    throw InputError("teleop.omega_max_deg_s: must be a finite number > 0, got " +
                     format_double(rad_to_deg(omega_max_radps)));
}

double clamp_axis(double a) {
  if (std::isnan(a)) return 0.0;
  // + 0.0 turns −0 into +0: joystick.csv writes "0" for both, and replay must give the same bits
  return (a < -1.0 ? -1.0 : (a > 1.0 ? 1.0 : a)) + 0.0;
}

TeleopCommand teleop_command(const StickAxes& axes, const TeleopConfig& cfg) {
  return {clamp_axis(axes.axis_lin) * cfg.v_max_mps, clamp_axis(axes.axis_ang) * cfg.omega_max_radps};
}

StickAxes stick_for_command(double v_mps, double omega_radps, const TeleopConfig& cfg) {
  return {clamp_axis(v_mps / cfg.v_max_mps), clamp_axis(omega_radps / cfg.omega_max_radps)};
}

}  // namespace fuselab
