#include "sensors/fiducial_finder.h"

#include <cmath>

#include "sensors/laser.h"

namespace fuselab {

std::vector<BrightPatch> all_bright_patches(const LaserScan& scan, double bright_threshold) {
  std::vector<BrightPatch> out;
  const int n = static_cast<int>(scan.size());
  int i = 0;
  while (i < n) {
    const auto ui = static_cast<std::size_t>(i);
    if (!(scan.intensity[ui] >= bright_threshold) || scan.hit_model[ui] < 0) {
      ++i;
      continue;
    }
    // extend the run while readings stay bright and on the same model
    const int model = scan.hit_model[ui];
    int j = i;
    double sum = 0.0;
    while (j < n && scan.intensity[static_cast<std::size_t>(j)] >= bright_threshold &&
           scan.hit_model[static_cast<std::size_t>(j)] == model) {
      sum += scan.range_m[static_cast<std::size_t>(j)];
      ++j;
    }
    BrightPatch p;
    p.model_index = model;
    p.first_reading = i;
    p.last_reading = j - 1;
    p.range_m = sum / (j - i);
    const auto f = static_cast<std::size_t>(p.first_reading), l = static_cast<std::size_t>(p.last_reading);
    p.bearing_rad = 0.5 * (scan.bearing_rad[f] + scan.bearing_rad[l]);
    const double x0 = scan.range_m[f] * std::cos(scan.bearing_rad[f]), y0 = scan.range_m[f] * std::sin(scan.bearing_rad[f]);
    const double x1 = scan.range_m[l] * std::cos(scan.bearing_rad[l]), y1 = scan.range_m[l] * std::sin(scan.bearing_rad[l]);
    p.width_m = std::hypot(x1 - x0, y1 - y0);
    out.push_back(p);
    i = j;
  }
  return out;
}

FiducialFinder::FiducialFinder(World& world, const FiducialConfig& config)
    : world_(&world), config_(config), caster_(world, kRayMask) {
  config_.validate();
}

bool FiducialFinder::line_of_sight(const Eigen::Isometry3d& X_WL, double bearing_rad, double range_m, int beacon_model) {
  const double reach = range_m - config_.los_margin_m;
  if (reach <= 0.0) return true;
  const Eigen::Vector3d p = X_WL.translation();
  RayHit h;
  if (tilt_rad(X_WL) > 0.002) {
    const Eigen::Vector3d d = X_WL.linear() * Eigen::Vector3d(std::cos(bearing_rad), std::sin(bearing_rad), 0.0);
    h = bullet_ray(world_->bullet(), p, p + reach * d, kRayMask);
  } else {
    const double yaw = planar_pose(X_WL).yaw + bearing_rad;
    dir_.assign(1, Eigen::Vector2d(std::cos(yaw), std::sin(yaw)));
    caster_.cast(p, dir_, reach, hit_);
    h = hit_[0];
  }
  return !h.hit() || h.surface().model_index == beacon_model;
}

void FiducialFinder::find(const LaserScan& scan, const Eigen::Isometry3d& X_WL, std::vector<FiducialDetection>& out,
                          std::vector<BrightPatch>* bright_patches) {
  out.clear();
  if (bright_patches) bright_patches->clear();
  patches_ = all_bright_patches(scan, config_.bright_threshold);
  const auto& models = world_->desc().models;
  for (BrightPatch& p : patches_) {
    const auto mi = static_cast<std::size_t>(p.model_index);
    p.fiducial_id = mi < models.size() && models[mi].fiducial_id ? *models[mi].fiducial_id : -1;
    if (p.fiducial_id < 0) {
      if (bright_patches) bright_patches->push_back(p);
      continue;
    }
    if (p.readings() < config_.min_readings || p.range_m > config_.max_range_m) continue;
    if (!line_of_sight(X_WL, p.bearing_rad, p.range_m, p.model_index)) continue;
    FiducialDetection d;
    d.id = p.fiducial_id;
    d.range_m = p.range_m;
    d.bearing_rad = p.bearing_rad;
    d.width_m = p.width_m;
    d.first_reading = p.first_reading;
    d.last_reading = p.last_reading;
    out.push_back(d);
  }
}

}  // namespace fuselab
