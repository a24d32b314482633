#pragma once
/// \file Run snapshots: an overhead orthographic view of the world with the robot (the caller's
/// SceneItems, flat-shaded: every surface in its own colour), with its trajectory and the trajectory's
/// start and end, the goal, its laser scan, behavior vectors (named colours, with a legend), the PTZ
/// camera's view wedge and frame, and a scale bar drawn over it.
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

/// A goal disc: where a run counts as arrived (a validation start's `goal`, `drive --goal`).
struct GoalOverlay {
  Vec2 xy_W;              ///< centre (unit: m)
  double radius_m = 0.3;  ///< (unit: m)
};

/// Everything drawn over the rendered world.
struct SnapshotOverlay {
  std::vector<Vec2> trajectory_W;  ///< robot positions over time (unit: m)
  Rgba trajectory_color{0.1f, 0.25f, 0.85f, 0.9f};
  std::optional<Pose2> robot_W;    ///< robot pose: origin of the arrows (and a heading tick)
  /// The robot's outline, a disc of this radius around robot_W: what is drawn from the robot (laser
  /// rays, the PTZ wedge, the arrows, the heading tick) starts at its edge and the trajectory stops
  /// there, so the rendered robot is seen in its own colours (unit: m).
  double robot_radius_m = 0.0;
  /// Start and end markers: a ring around the trajectory's first point (kStartColor, labelled START)
  /// and one around its last (kEndColor, END), each of radius marker_radius_px() and 3 px wide.
  bool markers = true;
  std::optional<GoalOverlay> goal;  ///< drawn as a translucent disc with an opaque rim (kGoalColor), GOAL
  /// A scale bar in the bottom-right corner: scale_bar_m() metres long, black (0, 0, 0) on a white box,
  /// with its length written under it ("1 M").
  bool scale_bar = true;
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

inline constexpr Rgba kStartColor{0.12f, 0.65f, 0.15f, 1.0f};  ///< start ring
inline constexpr Rgba kEndColor{0.8f, 0.0f, 0.4f, 1.0f};      ///< end ring
inline constexpr Rgba kGoalColor{0.95f, 0.72f, 0.0f, 1.0f};    ///< goal rim (its disc: the same at 25 % opacity)

/// Radius of the start and end rings: the robot's outline (SnapshotOverlay::robot_radius_m, 0.3 m when
/// 0) at `px_per_m`, and 4 px more (unit: pixels).
double marker_radius_px(const SnapshotOverlay& overlay, double px_per_m);

/// Length of the scale bar: 1 m, or the first of 2, 5, 10, 20, 50, 100 m that is at least 40 px long
/// at `px_per_m` (unit: m).
double scale_bar_m(double px_per_m);

}  // namespace fuselab
