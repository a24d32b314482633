#include "sensors/sonar.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"
#include "sensors/laser.h"

namespace fuselab {

SonarRing::SonarRing(World& world, const SonarConfig& config, std::uint64_t seed)
    : world_(&world), config_(config), rng_(seed), caster_(world, kRayMask) {
  config_.validate();
  const int n = config_.rays_per_cone;
  for (int i = 0; i < n; ++i)
    offset_rad_.push_back(n == 1 ? 0.0 : -config_.cone_rad / 2 + config_.cone_rad * i / (n - 1));
  dir_.resize(offset_rad_.size());
  hits_.resize(offset_rad_.size());
}

double SonarRing::echo_range_m(const Eigen::Isometry3d& X_WS) {
  const Eigen::Vector3d p = X_WS.translation();
  const double max_r = config_.max_range_m;
  const double cos_critical = std::cos(config_.critical_angle_rad);
  const bool tipped = tilt_rad(X_WS) > config_.planar_tilt_tolerance_rad;
  const double yaw = planar_pose(X_WS).yaw;
  if (tipped) {
    for (std::size_t i = 0; i < offset_rad_.size(); ++i) {
      const Eigen::Vector3d d = X_WS.linear() * Eigen::Vector3d(std::cos(offset_rad_[i]), std::sin(offset_rad_[i]), 0.0);
      hits_[i] = bullet_ray(world_->bullet(), p, p + max_r * d, kRayMask);
      dir_[i] = d.head<2>();
    }
  } else {
    for (std::size_t i = 0; i < offset_rad_.size(); ++i)
      dir_[i] = Eigen::Vector2d(std::cos(yaw + offset_rad_[i]), std::sin(yaw + offset_rad_[i]));
    caster_.cast(p, dir_, max_r, hits_);
  }
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < hits_.size(); ++i) {
    const RayHit& h = hits_[i];
    if (!h.hit()) continue;
    // incidence in the scan plane: cos = n · (−d) with both projected
    const Eigen::Vector2d n = h.normal_W.head<2>();
    const double nn = n.norm(), dn = dir_[i].norm();
    if (nn == 0.0 || dn == 0.0) continue;
    const double c = -n.dot(dir_[i]) / (nn * dn);
    if (c < cos_critical) continue;  // specular: the echo goes elsewhere
    best = std::min(best, h.range_m);
  }
  return best;
}

void SonarRing::scan(const std::vector<Eigen::Isometry3d>& X_W_transducers, double time_s, SonarScan& out) {
  if (static_cast<int>(X_W_transducers.size()) != config_.transducers)
    throw InputError("sonar: " + std::to_string(X_W_transducers.size()) + " transducer poses given, the config has " +
                     std::to_string(config_.transducers));
  out.time_s = time_s;
  out.max_range_m = config_.max_range_m;
  out.range_m.resize(X_W_transducers.size());
  for (std::size_t k = 0; k < X_W_transducers.size(); ++k) {
    const double r = echo_range_m(X_W_transducers[k]);
    if (!std::isfinite(r)) {
      out.range_m[k] = config_.max_range_m;
      continue;
    }
    const double noisy = config_.noise_sigma_m > 0.0 ? r + config_.noise_sigma_m * rng_.normal() : r;
    out.range_m[k] = std::clamp(noisy, config_.min_range_m, config_.max_range_m);
  }
}

}  // namespace fuselab
