#include "world/world_desc.h"

#include <algorithm>
#include <limits>

namespace fuselab {

bool ModelDesc::is_ground() const {
  bool any = false;
  for (const auto& l : links)
    for (const auto& c : l.collisions) {
      if (c.geometry.type != GeometryType::kPlane) return false;
      any = true;
    }
  return any;
}

Aabb geometry_aabb(const Geometry& g, const Eigen::Isometry3d& X_WG) {
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  switch (g.type) {
    case GeometryType::kBox: half = g.box_size / 2; break;
    case GeometryType::kCylinder: half = {g.radius, g.radius, g.length / 2}; break;
    case GeometryType::kSphere: half = {g.radius, g.radius, g.radius}; break;
    case GeometryType::kPlane: return {X_WG.translation(), X_WG.translation()};
    case GeometryType::kMesh: half = g.mesh_scale.cwiseAbs();  // refined by World from the mesh vertices
      break;
  }
  const Eigen::Matrix3d R = X_WG.linear().cwiseAbs();
  const Eigen::Vector3d e = R * half;
  return {X_WG.translation() - e, X_WG.translation() + e};
}

Aabb WorldDesc::bounds(double margin_m) const {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Aabb b{{inf, inf, inf}, {-inf, -inf, -inf}};
  bool any = false;
  for (const auto& m : models) {
    if (m.is_ground()) continue;
    for (const auto& l : m.links)
      for (const auto& c : l.collisions) {
        const Aabb a = geometry_aabb(c.geometry, m.X_WM * l.X_ML * c.X_LC);
        b.min = b.min.cwiseMin(a.min);
        b.max = b.max.cwiseMax(a.max);
        any = true;
      }
  }
  if (!any) b = Aabb{};
  b.min.array() -= margin_m;
  b.max.array() += margin_m;
  return b;
}

int WorldDesc::find_fiducial(int id) const {
  for (std::size_t i = 0; i < models.size(); ++i)
    if (models[i].fiducial_id && *models[i].fiducial_id == id) return static_cast<int>(i);
  return -1;
}

}  // namespace fuselab
