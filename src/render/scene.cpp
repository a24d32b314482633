#include "render/scene.h"

#include <cstddef>

#include "world/world.h"

namespace fuselab {
namespace {

bool bandable(const Geometry& g) { return g.type == GeometryType::kCylinder || g.type == GeometryType::kBox; }

// The geometries a link is drawn with, as (pose in link, geometry, colour).
struct LinkPart {
  Eigen::Isometry3d X_LG;
  Geometry geometry;
  Rgba color;
};

std::vector<LinkPart> link_parts(const LinkDesc& link) {
  std::vector<LinkPart> parts;
  for (const auto& v : link.visuals) parts.push_back({v.X_LV, v.geometry, v.color});
  if (parts.empty())
    for (const auto& c : link.collisions) parts.push_back({c.X_LC, c.geometry, Rgba{0.7f, 0.7f, 0.7f, 1.0f}});
  return parts;
}

}  // namespace

std::vector<SceneItem> scene_from_world(const WorldDesc& world) {
  std::vector<SceneItem> scene;
  for (std::size_t mi = 0; mi < world.models.size(); ++mi) {
    const ModelDesc& m = world.models[mi];
    const std::size_t first = scene.size();
    for (std::size_t li = 0; li < m.links.size(); ++li) {
      const LinkDesc& l = m.links[li];
      for (const auto& p : link_parts(l)) {
        SceneItem item;
        item.geometry = p.geometry;
        item.X_WG = m.X_WM * l.X_ML * p.X_LG;
        item.color = p.color;
        item.model_index = static_cast<int>(mi);
        item.link_index = static_cast<int>(li);
        scene.push_back(item);
      }
    }
    if (m.fiducial_id) {
      // The barcode goes on the model's first bandable geometry; without one, every part is marked.
      bool marked = false;
      for (std::size_t i = first; i < scene.size() && !marked; ++i)
        if (bandable(scene[i].geometry)) {
          scene[i].fiducial_id = *m.fiducial_id;
          marked = true;
        }
      for (std::size_t i = first; i < scene.size() && !marked; ++i) scene[i].fiducial_id = *m.fiducial_id;
    }
  }
  return scene;
}

void update_link_pose(std::vector<SceneItem>& scene, const WorldDesc& world, int model_index, int link_index,
                      const Eigen::Isometry3d& X_WL) {
  if (model_index < 0 || static_cast<std::size_t>(model_index) >= world.models.size()) return;
  const ModelDesc& m = world.models[static_cast<std::size_t>(model_index)];
  if (link_index < 0 || static_cast<std::size_t>(link_index) >= m.links.size()) return;
  const std::vector<LinkPart> parts = link_parts(m.links[static_cast<std::size_t>(link_index)]);
  std::size_t k = 0;
  for (auto& item : scene) {
    if (item.model_index != model_index || item.link_index != link_index) continue;
    if (k < parts.size()) item.X_WG = X_WL * parts[k].X_LG;
    ++k;
  }
}

void update_dynamic_bodies(std::vector<SceneItem>& scene, const World& world) {
  for (const WorldBody& b : world.bodies())
    if (!b.is_static && b.rigid) {
      const ModelDesc& model = world.desc().models[static_cast<std::size_t>(b.model_index)];
      const LinkDesc& link = model.links[static_cast<std::size_t>(b.link_index)];
      // the body frame is the link's inertial frame (World::build)
      const Eigen::Isometry3d X_WL = from_bt(b.rigid->getWorldTransform()) * link.X_LI.inverse();
      update_link_pose(scene, world.desc(), b.model_index, b.link_index, X_WL);
    }
}

}  // namespace fuselab
