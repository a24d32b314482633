#include "sensors/ptz_camera.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "core/error.h"

namespace fuselab {
namespace {

double step_towards(double value, double target, double max_step) {
  const double d = target - value;
  if (std::abs(d) <= max_step) return target;
  return value + (d > 0 ? max_step : -max_step);
}

}  // namespace

void PtzConfig::validate(const std::string& file) const {
  auto bad = [&](const std::string& what) { throw InputError(file, 0, "ptz: " + what); };
  if (!(pan_min_rad <= 0.0 && pan_max_rad >= 0.0 && pan_max_rad <= kPi && pan_min_rad >= -kPi))
    bad("pan limits must satisfy -180 <= pan_min <= 0 <= pan_max <= 180 deg");
  if (!(tilt_min_rad <= 0.0 && tilt_max_rad >= 0.0 && tilt_max_rad <= kPi / 2 && tilt_min_rad >= -kPi / 2))
    bad("tilt limits must satisfy -90 <= tilt_min <= 0 <= tilt_max <= 90 deg");
  if (!(pan_speed_radps > 0.0 && std::isfinite(pan_speed_radps))) bad("pan speed must be positive");
  if (!(tilt_speed_radps > 0.0 && std::isfinite(tilt_speed_radps))) bad("tilt speed must be positive");
  if (!(wide_hfov_rad > 0.0 && wide_hfov_rad < kPi)) bad("wide field of view must be in (0, 180) deg");
  if (!(zoom_max >= 1.0 && std::isfinite(zoom_max))) bad("zoom_max must be >= 1");
  if (!(zoom_rate_per_s > 0.0 && std::isfinite(zoom_rate_per_s))) bad("zoom rate must be positive");
  if (!(initial_zoom >= 1.0 && initial_zoom <= zoom_max))
    bad("zoom " + std::to_string(initial_zoom) + " is outside 1..zoom_max (a zoom factor is >= 1)");
  if (width < 1 || height < 1 || width > 4096 || height > 4096)
    bad("unsupported image size " + std::to_string(width) + "x" + std::to_string(height) + " (1..4096 each)");
  if (!(frame_rate_hz > 0.0 && std::isfinite(frame_rate_hz))) bad("frame rate must be positive");
}

PtzConfig PtzConfig::from_yaml(YamlMap& m) {
  PtzConfig c;
  m.get_deg("pan_min_deg", c.pan_min_rad, -180, 0);
  m.get_deg("pan_max_deg", c.pan_max_rad, 0, 180);
  m.get_deg("tilt_min_deg", c.tilt_min_rad, -90, 0);
  m.get_deg("tilt_max_deg", c.tilt_max_rad, 0, 90);
  m.get_deg("pan_speed_degps", c.pan_speed_radps, 1e-9, 1e6);
  m.get_deg("tilt_speed_degps", c.tilt_speed_radps, 1e-9, 1e6);
  m.get_deg("wide_hfov_deg", c.wide_hfov_rad, 1e-6, 179.999);
  m.get("zoom_max", c.zoom_max, 1.0, 1e6);
  m.get("zoom_rate_per_s", c.zoom_rate_per_s, 1e-9, 1e6);
  m.get("initial_zoom", c.initial_zoom, 1.0, c.zoom_max);
  m.get("width", c.width, 1, 4096);
  m.get("height", c.height, 1, 4096);
  m.get("frame_rate_hz", c.frame_rate_hz, 1e-9, 1e6);
  m.finish();
  try {
    c.validate(m.file());
  } catch (const InputError& e) {
    throw InputError(m.file(), m.line(), e.message());
  }
  return c;
}

PtzCamera::PtzCamera(const PtzConfig& config) : config_(config) {
  config_.validate();
  zoom_ = target_zoom_ = config_.initial_zoom;
}

void PtzCamera::set_target_pan(double pan_rad) {
  if (!std::isfinite(pan_rad)) throw InputError("pan", 0, "pan must be a finite angle");
  target_pan_rad_ = std::clamp(pan_rad, config_.pan_min_rad, config_.pan_max_rad);
}

void PtzCamera::set_target_tilt(double tilt_rad) {
  if (!std::isfinite(tilt_rad)) throw InputError("tilt", 0, "tilt must be a finite angle");
  target_tilt_rad_ = std::clamp(tilt_rad, config_.tilt_min_rad, config_.tilt_max_rad);
}

void PtzCamera::set_target_zoom(double zoom) {
  if (!(zoom >= 1.0) || !std::isfinite(zoom))
    throw InputError("zoom", 0, "zoom factor " + std::to_string(zoom) + " is below 1 (1 is the widest view)");
  if (zoom > config_.zoom_max)
    throw InputError("zoom", 0, "zoom factor " + std::to_string(zoom) + " is above the maximum " +
                                    std::to_string(config_.zoom_max));
  target_zoom_ = zoom;
}

void PtzCamera::set_target_hfov(double hfov_rad) {
  target_zoom_ = std::clamp(zoom_for_hfov(hfov_rad), 1.0, config_.zoom_max);
}

void PtzCamera::update(double dt_s) {
  assert(dt_s >= 0.0);
  pan_rad_ = step_towards(pan_rad_, target_pan_rad_, config_.pan_speed_radps * dt_s);
  tilt_rad_ = step_towards(tilt_rad_, target_tilt_rad_, config_.tilt_speed_radps * dt_s);
  zoom_ = step_towards(zoom_, target_zoom_, config_.zoom_rate_per_s * dt_s);
}

void PtzCamera::snap_to_targets() {
  pan_rad_ = target_pan_rad_;
  tilt_rad_ = target_tilt_rad_;
  zoom_ = target_zoom_;
}

bool PtzCamera::at_target() const {
  return pan_rad_ == target_pan_rad_ && tilt_rad_ == target_tilt_rad_ && zoom_ == target_zoom_;
}

double PtzCamera::hfov_for_zoom(double zoom) const { return 2.0 * std::atan(std::tan(0.5 * config_.wide_hfov_rad) / zoom); }

double PtzCamera::zoom_for_hfov(double hfov_rad) const {
  return std::tan(0.5 * config_.wide_hfov_rad) / std::tan(0.5 * hfov_rad);
}

double PtzCamera::vfov_rad() const {
  return 2.0 * std::atan(std::tan(0.5 * hfov_rad()) * config_.height / config_.width);
}

Eigen::Isometry3d PtzCamera::X_RC(const PtzMount& mount) const {
  return mount.X_RP * Eigen::AngleAxisd(pan_rad_, Eigen::Vector3d::UnitZ()) * mount.X_PT *
         Eigen::AngleAxisd(-tilt_rad_, Eigen::Vector3d::UnitY());
}

}  // namespace fuselab
