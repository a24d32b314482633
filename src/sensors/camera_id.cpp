#include "sensors/camera_id.h"

#include <cmath>

#include "core/error.h"

namespace fuselab {

void CameraIdConfig::validate(const std::string& file) const {
  auto bad = [&](const std::string& what) { throw InputError(file, 0, "camera_id: " + what); };
  if (!(beacon_height_m > 0.0 && std::isfinite(beacon_height_m))) bad("beacon_height_m must be positive");
  if (!std::isfinite(beacon_center_z_m)) bad("beacon_center_z_m must be finite");
  if (!(fill_fraction > 0.0 && fill_fraction <= 1.0)) bad("fill_fraction must be in (0, 1]");
  if (!(aim_tolerance_rad > 0.0)) bad("aim tolerance must be positive");
  if (confirm_frames < 1) bad("confirm_frames must be >= 1");
  if (max_frames < confirm_frames) bad("max_frames must be >= confirm_frames");
  if (!(timeout_s > 0.0)) bad("timeout_s must be positive");
}

CameraIdConfig CameraIdConfig::from_yaml(YamlMap& m) {
  CameraIdConfig c;
  m.get("beacon_height_m", c.beacon_height_m, 1e-6, 100.0);
  m.get("beacon_center_z_m", c.beacon_center_z_m, -100.0, 100.0);
  m.get("fill_fraction", c.fill_fraction, 1e-6, 1.0);
  m.get_deg("aim_tolerance_deg", c.aim_tolerance_rad, 1e-6, 90.0);
  m.get("confirm_frames", c.confirm_frames, 1, 1000);
  m.get("max_frames", c.max_frames, 1, 1000);
  m.get("timeout_s", c.timeout_s, 1e-6, 1e6);
  m.finish();
  try {
    c.validate(m.file());
  } catch (const InputError& e) {
    throw InputError(m.file(), m.line(), e.message());
  }
  return c;
}

CameraIdentifier::CameraIdentifier(PtzCamera& ptz, Renderer& renderer, const PtzMount& mount,
                                   const CameraIdConfig& config)
    : ptz_(ptz), renderer_(renderer), mount_(mount), config_(config) {
  config_.validate();
}

void CameraIdentifier::request(const FiducialDetection& detection) { queue_.push_back(detection); }

std::vector<CameraIdResult> CameraIdentifier::take_results() {
  std::vector<CameraIdResult> out;
  out.swap(results_);
  return out;
}

void CameraIdentifier::start_next(const Eigen::Isometry3d& X_WR) {
  current_ = queue_.front();
  queue_.pop_front();
  // The patch is on the beacon's surface; aim at its axis, at the bands' middle height.
  radius_est_m_ = std::max(0.0, 0.5 * current_.width_m);
  const double r = current_.range_m + radius_est_m_;
  const Eigen::Vector3d p_R(r * std::cos(current_.bearing_rad), r * std::sin(current_.bearing_rad),
                            config_.beacon_center_z_m);
  p_W_target_ = X_WR * p_R;
  state_ = CameraIdState::kSlewing;
  elapsed_s_ = 0.0;
  since_frame_s_ = 0.0;
  frames_ = 0;
  last_id_ = -1;
  streak_ = 0;
  agreement_sum_ = 0.0;
  disagreed_ = false;
}

void CameraIdentifier::aim(const Eigen::Isometry3d& X_WR, double& dist_m) {
  // Pan so the target is straight ahead of the pan axis, then tilt in the panned tilt frame.
  const Eigen::Vector3d p_R = X_WR.inverse() * p_W_target_;
  const Eigen::Vector3d p_P = mount_.X_RP.inverse() * p_R;
  const double pan = std::atan2(p_P.y(), p_P.x());
  const Eigen::Vector3d p_T = mount_.X_PT.inverse() * (Eigen::AngleAxisd(-pan, Eigen::Vector3d::UnitZ()) * p_P);
  const double tilt = std::atan2(p_T.z(), std::hypot(p_T.x(), p_T.y()));
  ptz_.set_target_pan(pan);
  ptz_.set_target_tilt(tilt);
  // Zoom so the bands fill fill_fraction of the image height at the beacon's front surface.
  dist_m = std::max(1e-3, p_T.norm() - radius_est_m_);
  const PtzConfig& pc = ptz_.config();
  const double half_v = std::atan(0.5 * config_.beacon_height_m / config_.fill_fraction / dist_m);
  const double half_h = std::atan(std::tan(half_v) * pc.width / pc.height);
  ptz_.set_target_hfov(2.0 * std::min(half_h, 0.5 * kPi - 1e-3));
}

void CameraIdentifier::finish(bool confident, const std::string& reason) {
  CameraIdResult res;
  res.detection = current_;
  res.confident = confident;
  res.frames = frames_;
  res.duration_s = elapsed_s_;
  if (confident) {
    res.detection.id = last_id_;
    res.detection.id_from_camera = true;
    res.confidence = agreement_sum_ / streak_;
  } else {
    res.detection.id = -1;
    res.detection.id_from_camera = false;
    res.reason = reason;
  }
  results_.push_back(res);
  ++looks_;
  looks_confident_ += confident ? 1 : 0;
  state_ = CameraIdState::kIdle;
}

void CameraIdentifier::update(double dt_s, const std::vector<SceneItem>& scene, const Eigen::Isometry3d& X_WR) {
  if (state_ == CameraIdState::kIdle) {
    if (queue_.empty()) return;
    start_next(X_WR);
  }
  elapsed_s_ += dt_s;
  double dist_m = 0.0;
  aim(X_WR, dist_m);
  ptz_.update(dt_s);
  if (elapsed_s_ > config_.timeout_s) {
    finish(false, "timed out");
    return;
  }
  const bool on_target = std::abs(ptz_.pan_rad() - ptz_.target_pan_rad()) <= config_.aim_tolerance_rad &&
                         std::abs(ptz_.tilt_rad() - ptz_.target_tilt_rad()) <= config_.aim_tolerance_rad &&
                         std::abs(ptz_.zoom() - ptz_.target_zoom()) <= 0.02 * ptz_.target_zoom();
  if (state_ == CameraIdState::kSlewing) {
    if (!on_target) return;
    state_ = CameraIdState::kReading;
    since_frame_s_ = ptz_.frame_period_s();  // the first frame right away
  } else {
    since_frame_s_ += dt_s;
  }
  if (since_frame_s_ + 1e-12 < ptz_.frame_period_s()) return;
  since_frame_s_ = 0.0;

  // Render what the camera sees now and read the bands.
  const PtzConfig& pc = ptz_.config();
  CameraView view = CameraView::perspective(X_WR * ptz_.X_RC(mount_), ptz_.hfov_rad(), pc.width, pc.height);
  renderer_.render_into(scene, view, frame_);
  ++frames_;
  ++total_frames_;
  Eigen::Vector2d px(0.5 * pc.width, 0.5 * pc.height);
  view.project(p_W_target_, px);
  const double expected_px = view.focal_px() * config_.beacon_height_m / dist_m;
  reading_ = decode_fiducial_bands(frame_, static_cast<int>(std::lround(px.x())), expected_px, config_.decoder);
  if (reading_.ok) {
    ++frames_read_;
    if (last_id_ >= 0 && reading_.id != last_id_) disagreed_ = true;
    if (reading_.id == last_id_) {
      ++streak_;
      agreement_sum_ += reading_.agreement;
    } else {
      streak_ = 1;
      agreement_sum_ = reading_.agreement;
    }
    last_id_ = reading_.id;
  } else {
    streak_ = 0;
    agreement_sum_ = 0.0;
  }
  if (disagreed_) {
    finish(false, "frames read different ids");
    return;
  }
  if (streak_ >= config_.confirm_frames) {
    finish(true, "");
    return;
  }
  if (frames_ >= config_.max_frames) finish(false, reading_.ok ? "not confirmed" : reading_.reason);
}

}  // namespace fuselab
