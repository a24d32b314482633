#pragma once
/// \file Run snapshots: an overhead orthographic view of the world with the robot (the caller's
/// SceneItems), its trajectory, its laser scan, behavior vectors (named colours, with a legend) and
/// the PTZ camera's view wedge and frame drawn over it.
#include <optional>
#include <string>
#include <vector>

#include "core/pose2.h"
#include "core/vec2.h"
#include "render/camera_view.h"
#include "render/image.h"
#include "render/renderer.h"
#include "render/scene.h"

namespace fuselab {

/// Which part of the world an overhead snapshot shows, and how finely.
struct OverheadOptions {
  /// World rectangle (unit: m); when empty (x_max ≤ x_min or y_max ≤ y_min), the scene's non-plane
  /// items' bounding box grown by margin_m.
  double x_min_m = 0, y_min_m = 0, x_max_m = 0, y_max_m = 0;
  double margin_m = 1.0;       ///< (unit: m)
  double px_per_m = 40.0;      ///< resolution (unit: pixels/m)
  int max_size_px = 2048;      ///< px_per_m is lowered so that neither side exceeds this (unit: pixels)
};

/// A laser scan to draw: rays (or end points) from its origin.
struct LaserOverlay {
  Pose2 origin_W;                   ///< the laser's planar pose in the world
  std::vector<double> bearing_rad;  ///< (unit: rad)
  std::vector<double> range_m;      ///< (unit: m)
  double max_range_m = 8.0;         ///< readings at or beyond this are drawn fainter (unit: m)
  bool rays = true;                 ///< rays from the origin; false: end points only
  Rgba color{0.9f, 0.1f, 0.1f, 0.35f};
};

/// One behavior vector, in the robot frame, drawn as an arrow from the robot.
struct ArrowOverlay {
  std::string name;  ///< legend label ("avoid", "wander", "fused")
  Vec2 vector_R;     ///< (unit: of the behavior; scaled by SnapshotOverlay::arrow_m_per_unit)
  Rgba color{0, 0, 0, 1};
};

/// The PTZ camera on the overhead view: its view wedge, and its latest frame as an inset.
struct PtzOverlay {
  Pose2 camera_W;           ///< the camera's planar pose (yaw = robot yaw + pan)
  double hfov_rad = 0.785;  ///< (unit: rad)
  double range_m = 3.0;     ///< wedge length drawn (unit: m)
  Image frame;              ///< inset in the top-right corner (empty: none)
};

/// Everything drawn over the rendered world.
struct SnapshotOverlay {
  std::vector<Vec2> trajectory_W;  ///< robot positions over time (unit: m)
  Rgba trajectory_color{0.1f, 0.25f, 0.85f, 0.9f};
  std::optional<Pose2> robot_W;    ///< robot pose: origin of the arrows (and a heading tick)
  std::optional<LaserOverlay> laser;
  std::vector<ArrowOverlay> vectors;
  double arrow_m_per_unit = 1.0;   ///< arrow length per unit of vector magnitude (unit: m)
  std::optional<PtzOverlay> ptz;
  bool legend = true;              ///< names and colours of the arrows, bottom-left
  std::string title;               ///< top-left text ("" for none)
};

/// The orthographic view an overhead snapshot of `scene` uses (size checked by CameraView::validate).
CameraView overhead_view(const std::vector<SceneItem>& scene, const OverheadOptions& options);

/// Renders the scene from above and draws the overlay.
Image overhead_snapshot(Renderer& renderer, const std::vector<SceneItem>& scene, const OverheadOptions& options,
                        const SnapshotOverlay& overlay);

/// World point → continuous pixel of an orthographic view.
Vec2 overhead_pixel(const CameraView& view, Vec2 p_W);

/// Distinct named colours for arrows: index 0.. (wraps around).
Rgba overlay_color(int index);

}  // namespace fuselab
