#pragma once
/// \file What the renderer draws of a simulation: the world's visuals (movable bodies where they are
/// now), the robot's URDF visuals at its current link poses, and overhead snapshots of a run.
#include <string>
#include <vector>

#include "render/image.h"
#include "render/renderer.h"
#include "render/scene.h"
#include "render/snapshot.h"
#include "sim/simulation.h"

namespace fuselab {

/// The robot's visuals at its current link poses (kinematic joints at their positions).
std::vector<SceneItem> robot_scene(const Robot& robot);

/// Caches the world's scene once and refreshes what moves.
class SimulationScene {
 public:
  explicit SimulationScene(const WorldDesc& world);
  /// World (dynamic bodies at their current poses) + robot, for `sim` as it is now.
  const std::vector<SceneItem>& update(Simulation& sim);

 private:
  std::vector<SceneItem> world_;
  std::vector<SceneItem> all_;
};

/// An overhead snapshot of `sim` now (render/snapshot.h): the world (its bounds and a 0.5 m margin,
/// `px_per_m`, the longer side at most 4096 px), the robot in its URDF's colours with its outline left
/// clear, its trajectory so far with start and end rings, the goal set_goal gave, its latest laser
/// scan and behavior vectors (and the fused one), a scale bar, `title` at the top, and in camera mode
/// the PTZ's view wedge and its last frame as an inset in the top-right corner.
Image overhead_snapshot_of(Simulation& sim, SimulationScene& scene, Renderer& renderer, const std::string& title,
                           double px_per_m = 40.0);

/// Width of the overhead snapshots of `paper`, `run`, `demo` and `drive --snapshot-every` unless
/// `--snapshot-width` says otherwise (unit: pixels).
inline constexpr int kDefaultSnapshotWidth_px = 1000;

/// InputError("--snapshot-width", 0, …) unless 100 ≤ width_px ≤ 4096 (kMaxImageSize).
void check_snapshot_width(int width_px);

/// The largest resolution at which overhead_snapshot_of's view of `world` fits width × height pixels;
/// a size ≤ 0 does not constrain (both ≤ 0: 40) (unit: pixels/m).
double overhead_px_per_m_to_fit(const WorldDesc& world, int width, int height);

/// The PTZ camera's pose in W for the robot's current pan/tilt joint positions.
Eigen::Isometry3d camera_pose(const Simulation& sim);

}  // namespace fuselab
