#pragma once
/// \file The Pioneer's sonar ring.
///
/// Each transducer is modelled as a planar fan of rays_per_cone rays spread evenly over its cone
/// (in its own horizontal plane, −cone/2 … +cone/2 about its x axis; one ray is the axis). A transducer
/// reads the nearest echo among its rays, plus seeded Gaussian noise, clamped to [min_range_m,
/// max_range_m]; no echo reads max_range_m.
///
/// Specular misses: a smooth wall reflects the pulse away from the transducer when the pulse meets it
/// obliquely. A ray whose angle between its reverse direction and the surface normal (the incidence
/// angle, measured in the scan plane) exceeds critical_angle_rad returns no echo for that ray; the
/// other rays of the cone may still echo. This is a simple per-ray model, not an acoustic one: no
/// multi-path echoes, no cross-talk, no beam-strength falloff over the cone.
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "core/rng.h"
#include "sensors/perception.h"
#include "sensors/ray_caster.h"
#include "sensors/sensor_config.h"
#include "world/world.h"

namespace fuselab {

class SonarRing {
 public:
  /// \param seed  seeds the ring's own noise generator. Throws InputError when the config is invalid.
  SonarRing(World& world, const SonarConfig& config, std::uint64_t seed);

  /// One ring cycle: X_W_transducers[i] is transducer i's pose in the world (x axis along its
  /// axis). Fills out.range_m (one per transducer), time_s and max_range_m; out.mount_R is left as the
  /// caller set it. Throws InputError when the number of poses is not config().transducers.
  void scan(const std::vector<Eigen::Isometry3d>& X_W_transducers, double time_s, SonarScan& out);

  /// Range of one transducer before noise (unit: m): nearest echo, or +inf when no ray echoes.
  double echo_range_m(const Eigen::Isometry3d& X_W_transducer);

  const SonarConfig& config() const { return config_; }
  /// Seconds between ring cycles (unit: s).
  double period_s() const { return 1.0 / config_.rate_hz; }

 private:
  World* world_;
  SonarConfig config_;
  Rng rng_;
  PlanarRayCaster caster_;
  std::vector<double> offset_rad_;
  std::vector<Eigen::Vector2d> dir_;
  std::vector<RayHit> hits_;
};

}  // namespace fuselab
