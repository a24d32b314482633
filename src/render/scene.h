#pragma once
/// \file What the renderer draws: a flat list of coloured geometries at world poses.
#include <Eigen/Geometry>
#include <vector>

#include "world/world_desc.h"

namespace fuselab {

/// One drawn geometry.
struct SceneItem {
  Geometry geometry;                                       ///< its shape (world_desc.h)
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();  ///< pose of the geometry in the world
  /// Diffuse colour. For a mesh whose file gives material colours, those are multiplied by this
  /// (leave it white to see the file's colours).
  Rgba color{0.7f, 0.7f, 0.7f, 1.0f};
  /// 0..63: a fiducial, drawn as its three colour bands stacked along the geometry's z (cylinder or
  /// box; each band 1/3 of the height, top band on +z), `color` unused. -1: an ordinary geometry.
  int fiducial_id = -1;
  int model_index = -1;  ///< WorldDesc model it came from, -1 for none (the robot, overlays)
  int link_index = -1;   ///< link within that model, -1 for none
};

/// The visuals of every model of `world` at their described poses (static and dynamic alike: the
/// caller updates the X_WG of dynamic models' items from the physics each frame, finding them by
/// model_index / link_index). A model without visuals is drawn from its collisions (grey). The visual of
/// a fiducial model (the first cylinder or box of it, else every visual) carries its fiducial_id.
std::vector<SceneItem> scene_from_world(const WorldDesc& world);

/// Moves every item of (model_index, link_index) so that the link is at X_WL: X_WG ← X_WL · X_LG,
/// where X_LG is the item's pose in its link as described in `world` (used for dynamic models).
void update_link_pose(std::vector<SceneItem>& scene, const WorldDesc& world, int model_index, int link_index,
                      const Eigen::Isometry3d& X_WL);

class World;

/// Moves the items of every dynamic body of `world` (a rigid body, not static) to the body's current
/// pose in the physics: what a camera frame or snapshot of `world` as it is now must draw.
void update_dynamic_bodies(std::vector<SceneItem>& scene, const World& world);

}  // namespace fuselab
