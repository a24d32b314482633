#include "core/error.h"
#include "core/yaml.h"
#include "behaviors/command_mapping.h"

#include <algorithm>
#include <cmath>

#include "core/angles.h"
#include "core/error.h"
#include "core/format.h"

namespace fuselab {

CommandMappingConfig CommandMappingConfig::from_yaml(const YAML::Node& node, const std::string& file,
                                                     const std::string& where) {
  CommandMappingConfig c;
  YamlMap m(node, file, where);
  m.get("v_fwd_mps", c.v_fwd_mps, 0.0, 100.0);
  m.get("v_rev_mps", c.v_rev_mps, 0.0, 100.0);
  double turn_deg = rad_to_deg(c.omega_turn_radps), max_deg = rad_to_deg(c.omega_max_radps);
  m.get("omega_turn_deg_s", turn_deg, 0.0, 1e4);
  m.get("omega_max_deg_s", max_deg, 0.0, 1e4);
  if (m.has("omega_turn_deg_s")) c.omega_turn_radps = deg_to_rad(turn_deg);
  if (m.has("omega_max_deg_s")) c.omega_max_radps = deg_to_rad(max_deg);
  m.get("k_omega", c.k_omega, 0.0, 1e4);
  m.get("epsilon", c.epsilon, 0.0, 1e300);
  m.finish();
  c.validate(file, m.line());
  return c;
}

void CommandMappingConfig::validate(const std::string& file, int line) const {
  const auto positive = [](double x) { return x > 0.0 && std::isfinite(x); };
  if (!positive(v_fwd_mps)) throw InputError(file, line, "v_fwd_mps must be > 0");
  if (!positive(v_rev_mps)) throw InputError(file, line, "v_rev_mps must be > 0");
  if (!positive(omega_turn_radps)) throw InputError(file, line, "omega_turn_deg_s must be > 0");
  if (!positive(omega_max_radps)) throw InputError(file, line, "omega_max_deg_s must be > 0");
  if (!positive(k_omega)) throw InputError(file, line, "k_omega must be > 0");
  if (!(epsilon >= 0.0) || !std::isfinite(epsilon)) throw InputError(file, line, "epsilon must be ≥ 0");
  if (omega_turn_radps > omega_max_radps) throw InputError(file, line, "omega_turn_deg_s exceeds omega_max_deg_s");
  if (k_omega * (0.25 * kPi) > omega_max_radps)
    throw InputError(file, line,
                     "k_omega·45° = " + format_double(rad_to_deg(k_omega * 0.25 * kPi)) +
                         "°/s exceeds omega_max_deg_s: the mapping would saturate and lose its inverse");
}

CommandMapping::CommandMapping(const CommandMappingConfig& cfg) : cfg_(cfg) { cfg_.validate(); }

double CommandMapping::cap(double omega) const {
  return std::clamp(omega, -cfg_.omega_max_radps, cfg_.omega_max_radps);
}

Command CommandMapping::map(Vec2 f) const {
  const double norm = f.norm();
  if (!(norm >= cfg_.epsilon) || norm == 0.0) return {};  // |f| < ε, f = 0 or NaN: stop
  const double theta = std::atan2(f.y, f.x);
  const double ay = std::abs(f.y);
  if (f.x >= ay) return {cfg_.v_fwd_mps, cap(cfg_.k_omega * theta)};
  if (-f.x >= ay) {
    const double s = theta > 0.0 ? 1.0 : -1.0;  // θ is ±π-ish here, never 0
    return {-cfg_.v_rev_mps, cap(cfg_.k_omega * (theta - s * kPi))};
  }
  return {0.0, theta > 0.0 ? cfg_.omega_turn_radps : -cfg_.omega_turn_radps};
}

std::optional<double> CommandMapping::inverse(double v, double omega) const {
  if (!std::isfinite(v) || !std::isfinite(omega)) return std::nullopt;
  if (v > 0.0) return omega / cfg_.k_omega;
  if (v < 0.0) {
    if (omega == 0.0) return kPi;
    return omega / cfg_.k_omega - (omega > 0.0 ? kPi : -kPi);
  }
  return std::nullopt;
}

}  // namespace fuselab
