#include "sensors/laser.h"

#include <algorithm>
#include <cmath>

namespace fuselab {

Pose2 planar_pose(const Eigen::Isometry3d& X_W) {
  const Eigen::Vector3d x = X_W.linear().col(0);
  return {X_W.translation().x(), X_W.translation().y(), std::atan2(x.y(), x.x())};
}

double tilt_rad(const Eigen::Isometry3d& X_W) {
  const double c = std::clamp(X_W.linear()(2, 2), -1.0, 1.0);
  // acos loses precision near 0: use the horizontal part of the z axis instead
  const double s = std::hypot(X_W.linear()(0, 2), X_W.linear()(1, 2));
  return std::atan2(s, c);
}

Laser::Laser(World& world, const LaserConfig& config, std::uint64_t seed)
    : world_(&world), config_(config), rng_(seed), caster_(world, kRayMask) {
  config_.validate();
  const auto n = static_cast<std::size_t>(config_.samples);
  bearing_rad_.resize(n);
  cos_b_.resize(n);
  sin_b_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double b = n == 1 ? 0.0 : -config_.fov_rad / 2 + config_.fov_rad * static_cast<double>(i) / static_cast<double>(n - 1);
    bearing_rad_[i] = b;
    cos_b_[i] = std::cos(b);
    sin_b_[i] = std::sin(b);
  }
  dir_W_.resize(n);
  hits_.resize(n);
}

void Laser::scan(const Eigen::Isometry3d& X_WL, double time_s, LaserScan& out) {
  const std::size_t n = bearing_rad_.size();
  const double max_r = config_.max_range_m;
  out.time_s = time_s;
  out.origin_W = planar_pose(X_WL);
  out.max_range_m = max_r;
  out.bearing_rad.resize(n);
  out.range_m.resize(n);
  out.intensity.resize(n);
  out.hit_model.resize(n);
  std::copy(bearing_rad_.begin(), bearing_rad_.end(), out.bearing_rad.begin());

  const Eigen::Vector3d p = X_WL.translation();
  last_used_bullet_ = config_.use_bullet_raytest || tilt_rad(X_WL) > config_.planar_tilt_tolerance_rad;
  if (last_used_bullet_) {
    const Eigen::Matrix3d& R = X_WL.linear();
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d d = R * Eigen::Vector3d(cos_b_[i], sin_b_[i], 0.0);
      hits_[i] = bullet_ray(world_->bullet(), p, p + d * max_r, kRayMask);
    }
  } else {
    const double c = std::cos(out.origin_W.yaw), s = std::sin(out.origin_W.yaw);
    for (std::size_t i = 0; i < n; ++i) dir_W_[i] = {c * cos_b_[i] - s * sin_b_[i], s * cos_b_[i] + c * sin_b_[i]};
    const double step = n > 1 ? config_.fov_rad / static_cast<double>(n - 1) : 0.0;
    caster_.cast_fan(p, out.origin_W.yaw - config_.fov_rad / 2, step, dir_W_, max_r, hits_);
  }

  const double sigma = config_.noise_sigma_m, res = config_.range_resolution_m;
  for (std::size_t i = 0; i < n; ++i) {
    const RayHit& h = hits_[i];
    if (!h.hit()) {
      out.range_m[i] = max_r;
      out.intensity[i] = 0.0;
      out.hit_model[i] = -1;
      continue;
    }
    double r = h.range_m;
    if (sigma > 0.0) r += sigma * rng_.normal();
    if (res > 0.0) r = std::round(r / res) * res;
    out.range_m[i] = std::clamp(r, 0.0, max_r);
    const SurfaceInfo& surf = h.surface();
    out.intensity[i] = surf.laser_retro;
    out.hit_model[i] = surf.model_index;
  }
}

}  // namespace fuselab
