#pragma once
/// \file Triangle meshes from files (OBJ, STL, DAE, … through assimp), shared by physics and rendering.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "world/world_desc.h"

namespace fuselab {

/// One mesh file's triangles, all sub-meshes merged, in the file's own units and frame.
struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3f> normals;  ///< per vertex
  std::vector<Rgba> colors;              ///< per vertex (material diffuse colour)
  std::vector<std::uint32_t> indices;    ///< three per triangle
  bool has_material_color = false;       ///< true when the file gave a diffuse colour
};

/// Loads (once, then from a process-wide cache) the mesh at `path`. Throws InputError naming the
/// file when it is missing, unreadable, or holds no triangles.
std::shared_ptr<const TriangleMesh> load_mesh(const std::string& path);

}  // namespace fuselab
