#pragma once
/// \file Ray casting for the range sensors: Bullet's closest-hit rayTest with the sensors' filter,
/// and a fast, exact caster for fans of horizontal rays.
///
/// PlanarRayCaster slices every collision shape the rays may see (kRayMask) with the horizontal plane
/// z = h of the scan, in double: an upright or tilted box becomes a convex polygon (its edges as
/// segments), an upright cylinder or a sphere a circle, a static triangle mesh the segments where its
/// triangles cross the plane, compound children each on their own. Shapes it cannot slice exactly
/// (tilted cylinders, convex hulls, cones, capsules, planes) keep their 2-D bounding box and are
/// handed to Bullet's single-object ray test for the rays that cross that box. The 2-D primitives go
/// into a uniform grid that every ray walks cell by cell (Amanatides–Woo), with exact segment and
/// circle intersections. Static shapes are sliced once and cached while World::structure_version(),
/// the number of collision objects and the slice (the plane stays within the z band where no static
/// slice changes) are unchanged; dynamic bodies are re-sliced from their current transform at every
/// cast, so a moving body is seen where it is in this step.
///
/// Not thread-safe: one caster per thread, and one world per thread (docs/toolchain.md, trap 6).
#include <btBulletDynamicsCommon.h>

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <vector>

#include "world/world.h"

namespace fuselab {

/// The closest hit of one ray.
struct RayHit {
  double range_m = 0.0;                       ///< distance from the ray's origin (unit: m); its length when no hit
  const btCollisionObject* object = nullptr;  ///< nullptr when nothing was hit
  int child = -1;                             ///< compound child index, -1 for a plain shape
  Eigen::Vector3d normal_W{0, 0, 0};          ///< surface normal at the hit, world frame, facing the ray (unit vector)
  bool hit() const { return object != nullptr; }
  /// The surface hit (the "no surface" SurfaceInfo when nothing was hit).
  const SurfaceInfo& surface() const { return World::surface(object, child); }
};

/// One closest-hit btCollisionWorld::rayTest from from_W to to_W, seeing objects whose group is in
/// `mask` (default: static and dynamic bodies, never the floor or the robot).
RayHit bullet_ray(const btCollisionWorld& world, const Eigen::Vector3d& from_W, const Eigen::Vector3d& to_W,
                  int mask = kRayMask);

/// Counters, for tests and benchmarks.
struct RayCasterStats {
  std::uint64_t static_slices = 0;    ///< times the static geometry was sliced (cache misses)
  std::uint64_t rays = 0;             ///< rays cast
  std::uint64_t fallback_tests = 0;   ///< Bullet single-object ray tests for shapes not sliced
  std::uint64_t fan_casts = 0;        ///< cast_fan calls answered by the angular pass (not the grid walk)
  std::size_t static_primitives = 0;  ///< 2-D primitives of the current static slice
  std::size_t dynamic_primitives = 0; ///< 2-D primitives of the last dynamic slice
};

/// Fast exact caster for fans of horizontal rays from one origin (see the file comment).
class PlanarRayCaster {
 public:
  /// \param mask  collision groups the rays see
  explicit PlanarRayCaster(World& world, int mask = kRayMask);
  ~PlanarRayCaster();
  PlanarRayCaster(const PlanarRayCaster&) = delete;
  PlanarRayCaster& operator=(const PlanarRayCaster&) = delete;

  /// Casts one horizontal ray per direction from origin_W (the scan plane is z = origin_W.z()).
  /// \param dir_W  unit directions in the world's xy plane
  /// \param max_range_m  ray length (unit: m)
  /// \param out  resized to dir_W.size(); a ray that hits nothing has object == nullptr, range_m = max_range_m
  void cast(const Eigen::Vector3d& origin_W, const std::vector<Eigen::Vector2d>& dir_W, double max_range_m,
            std::vector<RayHit>& out);

  /// The same answers as cast() for a fan: dir_W[i] points at first_rad + i * step_rad (to within
  /// 1e-9 rad), step_rad > 0, spanning less than a turn. When the static slice is small and all
  /// segments and circles, each primitive is tested only against the rays of its angular extent
  /// (bounded with a margin, then the same exact test), instead of every ray walking the grid.
  /// Only which of two primitives a ray meets at exactly the same range may differ from cast():
  /// here the first in slice order.
  void cast_fan(const Eigen::Vector3d& origin_W, double first_rad, double step_rad,
                const std::vector<Eigen::Vector2d>& dir_W, double max_range_m, std::vector<RayHit>& out);

  const RayCasterStats& stats() const { return stats_; }
  World& world() { return *world_; }

 private:
  struct Impl;
  void prepare(const Eigen::Vector3d& origin_W, double max_range_m);
  World* world_;
  int mask_;
  RayCasterStats stats_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fuselab
