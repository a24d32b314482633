#pragma once
/// \file What a world file describes, independent of any physics engine: models, links, their
/// collision and visual geometry, surfaces (laser reflectance, friction) and fiducial ids.
/// Built by the SDF loader (sdf_loader.h) or by hand in tests; turned into Bullet bodies by World.
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace fuselab {

enum class GeometryType { kBox, kCylinder, kSphere, kPlane, kMesh };

/// One primitive or mesh. Cylinders are along their local z axis, as in SDF and URDF.
struct Geometry {
  GeometryType type = GeometryType::kBox;
  Eigen::Vector3d box_size{1, 1, 1};       ///< full edge lengths (unit: metres)
  double radius = 0.0;                     ///< cylinder or sphere radius (unit: metres)
  double length = 0.0;                     ///< cylinder length along z (unit: metres)
  Eigen::Vector3d plane_normal{0, 0, 1};   ///< plane normal (unit vector)
  Eigen::Vector2d plane_size{100, 100};    ///< plane extent, for drawing only (unit: metres)
  std::string mesh_path;                   ///< resolved absolute path of a mesh file
  Eigen::Vector3d mesh_scale{1, 1, 1};
};

/// RGBA colour, components in [0, 1].
using Rgba = std::array<float, 4>;

struct CollisionDesc {
  std::string name;
  Eigen::Isometry3d X_LC = Eigen::Isometry3d::Identity();  ///< pose in the link frame
  Geometry geometry;
  double laser_retro = 0.0;  ///< intensity the laser reports for this surface (SDF <laser_retro>)
  double friction = 0.8;     ///< Coulomb friction coefficient (SDF <surface><friction><ode><mu>)
};

struct VisualDesc {
  std::string name;
  Eigen::Isometry3d X_LV = Eigen::Isometry3d::Identity();  ///< pose in the link frame
  Geometry geometry;
  Rgba color{0.7f, 0.7f, 0.7f, 1.0f};  ///< diffuse colour (SDF <material><diffuse>)
};

struct LinkDesc {
  std::string name;
  Eigen::Isometry3d X_ML = Eigen::Isometry3d::Identity();  ///< pose in the model frame
  double mass_kg = 0.0;                                    ///< (unit: kg); 0 for static models
  Eigen::Vector3d inertia_diag{0, 0, 0};                   ///< principal moments at the CoM (unit: kg m²)
  Eigen::Isometry3d X_LI = Eigen::Isometry3d::Identity();  ///< inertial frame (CoM) in the link frame
  std::vector<CollisionDesc> collisions;
  std::vector<VisualDesc> visuals;
};

struct ModelDesc {
  std::string name;
  bool is_static = true;
  Eigen::Isometry3d X_WM = Eigen::Isometry3d::Identity();  ///< pose in the world frame
  std::vector<LinkDesc> links;
  std::optional<int> fiducial_id;  ///< <fuselab:fiducial id="N"/>, 0..63
  int source_line = 0;             ///< line of the <model> element in its file
  /// True for the ground plane (a model whose only geometry is a plane): left out of the bounds.
  bool is_ground() const;
};

/// Axis-aligned box (unit: metres).
struct Aabb {
  Eigen::Vector3d min{0, 0, 0};
  Eigen::Vector3d max{0, 0, 0};
  bool contains_xy(double x, double y) const { return x >= min.x() && x <= max.x() && y >= min.y() && y <= max.y(); }
};

struct WorldDesc {
  std::string name;
  std::string file;  ///< the file it came from ("" when built by hand)
  std::vector<ModelDesc> models;
  /// The bounding box of every model but the ground, grown by `margin_m` on each side (docs/architecture.md: 5 m).
  Aabb bounds(double margin_m = 5.0) const;
  /// Index of the model carrying fiducial `id`, or -1.
  int find_fiducial(int id) const;
};

/// World-frame AABB of one geometry placed at X_WG (planes give an empty box at their origin).
Aabb geometry_aabb(const Geometry& g, const Eigen::Isometry3d& X_WG);

}  // namespace fuselab
