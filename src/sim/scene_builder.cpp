#include "sim/scene_builder.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"

namespace fuselab {

namespace {
constexpr double kOverheadMargin_m = 0.5;  // around the world's bounds in overhead snapshots
}  // namespace

std::vector<SceneItem> robot_scene(const Robot& robot) {
  std::vector<SceneItem> items;
  const RobotModel& m = robot.model();
  for (std::size_t l = 0; l < m.links.size(); ++l) {
    if (m.links[l].visuals.empty()) continue;
    const Eigen::Isometry3d X_WL = robot.link_pose(static_cast<int>(l));
    for (const auto& v : m.links[l].visuals) {
      SceneItem it;
      it.geometry = v.geometry;
      it.X_WG = X_WL * v.X_LV;
      it.color = v.color;
      items.push_back(it);
    }
  }
  return items;
}

SimulationScene::SimulationScene(const WorldDesc& world) : world_(scene_from_world(world)) {}

const std::vector<SceneItem>& SimulationScene::update(Simulation& sim) {
  update_dynamic_bodies(world_, sim.world());
  all_ = world_;
  const auto robot = robot_scene(sim.robot());
  all_.insert(all_.end(), robot.begin(), robot.end());
  return all_;
}

Eigen::Isometry3d camera_pose(const Simulation& sim) {
  return const_cast<Simulation&>(sim).robot().link_pose(sim.config().mounts.camera_link);
}

Image overhead_snapshot_of(Simulation& sim, SimulationScene& scene, Renderer& renderer, const std::string& title,
                           double px_per_m) {
  SnapshotOverlay o;
  for (const auto& s : sim.trajectory()) o.trajectory_W.push_back(s.X_WR.position());
  o.trajectory_W.push_back(sim.pose().position());
  o.robot_W = sim.pose();
  const LaserScan& scan = sim.perception().laser;
  if (scan.time_s >= 0) {
    LaserOverlay l;
    l.origin_W = scan.origin_W;
    l.bearing_rad = scan.bearing_rad;
    l.range_m = scan.range_m;
    l.max_range_m = scan.max_range_m;
    o.laser = l;
  }
  // arrows: each behavior's weighted vector and the fused one, scaled so the longest is 1.5 m
  Vec2 fused;
  double longest = 1e-12;
  for (std::size_t i = 0; i < sim.behavior_vectors().size(); ++i) {
    const Vec2 v = sim.weights()[i] * sim.behavior_vectors()[i];
    fused += v;
    longest = std::max(longest, v.norm());
    o.vectors.push_back(ArrowOverlay{sim.behavior_names()[i] + " x" + std::to_string(sim.weights()[i]).substr(0, 5), v,
                                     overlay_color(static_cast<int>(i))});
  }
  if (!o.vectors.empty()) {
    longest = std::max(longest, fused.norm());
    o.vectors.push_back(ArrowOverlay{"fused", fused, Rgba{0, 0, 0, 1}});
    o.arrow_m_per_unit = 1.5 / longest;
  }
  o.title = title;
  // the robot's outline: the disc around R that holds its collision shapes' box
  const Eigen::AlignedBox2d fp = sim.robot().model().footprint();
  if (!fp.isEmpty())
    for (const auto& c : {fp.min(), fp.max(), Eigen::Vector2d(fp.min().x(), fp.max().y()), Eigen::Vector2d(fp.max().x(), fp.min().y())})
      o.robot_radius_m = std::max(o.robot_radius_m, c.norm());
  if (const auto& g = sim.goal()) o.goal = GoalOverlay{g->xy_W, g->radius_m};
  // camera mode: the PTZ's view wedge and its last frame
  if (const PtzCamera* ptz = sim.ptz()) {
    PtzOverlay p;
    const Eigen::Isometry3d X_WC = camera_pose(sim);
    const Eigen::Vector3d ax = X_WC.linear().col(0);
    p.camera_W = Pose2{X_WC.translation().x(), X_WC.translation().y(), std::atan2(ax.y(), ax.x())};
    p.hfov_rad = ptz->hfov_rad();
    if (const CameraIdentifier* id = sim.camera_identifier()) p.frame = id->last_frame();
    o.ptz = p;
  }
  OverheadOptions opt;
  opt.px_per_m = px_per_m;
  opt.max_size_px = kMaxImageSize;
  const Aabb b = sim.world().desc().bounds(0.0);
  opt.x_min_m = b.min.x() - kOverheadMargin_m;
  opt.y_min_m = b.min.y() - kOverheadMargin_m;
  opt.x_max_m = b.max.x() + kOverheadMargin_m;
  opt.y_max_m = b.max.y() + kOverheadMargin_m;
  return overhead_snapshot(renderer, scene.update(sim), opt, o);
}

void check_snapshot_width(int width_px) {
  if (width_px < 100 || width_px > kMaxImageSize)
    throw InputError("--snapshot-width", 0, "must be between 100 and " + std::to_string(kMaxImageSize) + " pixels, got " + std::to_string(width_px));
}

double overhead_px_per_m_to_fit(const WorldDesc& world, int width, int height) {
  if (width <= 0 && height <= 0) return 40.0;
  const Aabb b = world.bounds(0.0);
  const double ex = b.max.x() - b.min.x() + 2 * kOverheadMargin_m, ey = b.max.y() - b.min.y() + 2 * kOverheadMargin_m;
  return std::min(width > 0 ? width / ex : 1e9, height > 0 ? height / ey : 1e9);
}

}  // namespace fuselab
