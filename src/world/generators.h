#pragma once
/// \file World generators: SDF text for the paper's scenario worlds (parallel corridors; a narrow
/// gap with a bypass), FuseLab's third scenario (a fork: a narrow direct way and a wide detour) and
/// for benchmark arenas. Each returns SDF that loads with load_sdf_world and
/// opens in Gazebo, with its layout both as a C++ struct and as an XML comment near the top of the
/// file (`<!-- fuselab-layout ... -->`). Every number is written in shortest round-trip form.
///
/// Frames: world W, x east, y north, z up; the floor is z = 0. Walls stand on the floor.
/// Bad options throw InputError("--flag", 0, message), the flag being the CLI's name for the option.
#include <cstdint>
#include <string>
#include <vector>

#include "core/vec2.h"

namespace fuselab {

/// An axis-aligned rectangle in the floor plane (unit: metres).
struct Rect2 {
  double x_min_m = 0.0;
  double x_max_m = 0.0;
  double y_min_m = 0.0;
  double y_max_m = 0.0;
  bool contains(Vec2 p) const { return p.x >= x_min_m && p.x <= x_max_m && p.y >= y_min_m && p.y <= y_max_m; }
  Vec2 center() const { return {(x_min_m + x_max_m) / 2, (y_min_m + y_max_m) / 2}; }
};

/// Walls and fiducials shared by every generator.
struct WallStyle {
  double thickness_m = 0.1;  ///< boundary walls' thickness (unit: m), CLI --wall-thickness
  double height_m = 0.5;     ///< height of walls and blocks (unit: m), CLI --wall-height
};

/// The fiducial model every generator uses: an upright static cylinder whose collision has
/// <laser_retro>1</laser_retro> and which carries <fuselab:fiducial id="N"/>.
inline constexpr double kFiducialRadius_m = 0.1;  ///< (unit: m)
inline constexpr double kFiducialHeight_m = 0.6;  ///< (unit: m)

// ---------------------------------------------------------------------------------------------
// Scenario 1: parallel corridors.

/// Options of `fuselab world corridors`.
struct CorridorsOptions {
  /// Clear widths, wall face to wall face, south to north (unit: m), CLI --widths 0.7,1.2,2.0 (narrow chosen so that the paper's mean weights of a medium demonstration refuse it: config/scenario1.yaml).
  std::vector<double> widths_m{0.7, 1.2, 2.0};
  double length_m = 5.0;          ///< corridor length along +x, entrance x = 0 (unit: m), CLI --length
  double spacing_m = 3.0;         ///< distance between neighbouring centre lines, >= 2.5 (unit: m), CLI --spacing
  double start_depth_m = 4.0;     ///< depth of the open start area west of x = 0, >= 4 (unit: m), CLI --start-depth
  double goal_depth_m = 4.0;      ///< depth of the open goal area east of x = length, >= 4 (unit: m), CLI --goal-depth
  double goal_offset_m = 2.0;     ///< goal fiducial's distance east of the exits (unit: m), CLI --goal-offset
  int goal_fiducial_id = 1;       ///< id of the goal fiducial, 0..63, CLI --goal-id
  WallStyle walls;
  std::string world_name = "corridors";  ///< SDF world name, CLI --name
};

/// One corridor: its centre line is y = y_m from x_begin_m (entrance) to x_end_m (exit).
struct CorridorInfo {
  double y_m = 0.0;        ///< centre line (unit: m)
  double width_m = 0.0;    ///< clear width, wall face to wall face (unit: m)
  double x_begin_m = 0.0;  ///< entrance (unit: m)
  double x_end_m = 0.0;    ///< exit (unit: m)
};

/// Where things are in a corridors world.
struct CorridorsLayout {
  std::vector<CorridorInfo> corridors;  ///< in the order of CorridorsOptions::widths_m (south to north)
  Rect2 interior;                       ///< the free space inside the boundary walls' inner faces
  Rect2 start_area;                     ///< open area west of the entrances
  Rect2 goal_area;                      ///< open area east of the exits
  Vec2 goal_xy;                         ///< goal fiducial centre (unit: m)
  int goal_fiducial_id = 1;
  int middle_index = 0;                 ///< the corridor whose axis the goal is on (widths.size() / 2)
};

/// Validates the options and computes the layout (no SDF).
CorridorsLayout corridors_layout(const CorridorsOptions& options);
/// SDF text of the corridors world; `layout_out` (optional) receives its layout.
std::string generate_corridors(const CorridorsOptions& options, CorridorsLayout* layout_out = nullptr);

// ---------------------------------------------------------------------------------------------
// Scenario 2: a narrow gap through a block, with a bypass around its north side.

/// Options of `fuselab world gap`.
struct GapOptions {
  double gap_width_m = 1.0;      ///< clear width of the corridor through the block (unit: m), CLI --gap-width
  double gap_length_m = 4.0;     ///< its length along +x, mouth at x = 0 (unit: m), CLI --gap-length
  double block_width_m = 2.0;    ///< block extent north and south of the gap, from its faces (unit: m), CLI --block-width
  double bypass_width_m = 3.0;   ///< clear width of the bypass north of the block, >= 2.5 (unit: m), CLI --bypass-width
  double start_depth_m = 4.0;    ///< depth of the start area west of the mouth, >= 4 (unit: m), CLI --start-depth
  double goal_depth_m = 4.0;     ///< depth of the goal area east of the block, >= 4 (unit: m), CLI --goal-depth
  double goal_offset_m = 2.0;    ///< goal fiducial's distance east of the gap's exit (unit: m), CLI --goal-offset
  int goal_fiducial_id = 1;      ///< id of the goal fiducial, 0..63, CLI --goal-id
  WallStyle walls;
  std::string world_name = "gap";  ///< SDF world name, CLI --name
};

/// Where things are in a gap world. The start→goal axis is y = 0.
struct GapLayout {
  Vec2 mouth_xy;                  ///< centre of the gap's west mouth, (0, 0) (unit: m)
  Vec2 exit_xy;                   ///< centre of its east exit (unit: m)
  double gap_width_m = 0.0;       ///< clear width (unit: m)
  Rect2 block;                    ///< the obstacle block, gap included (unit: m)
  Rect2 bypass;                   ///< the clear channel north of the block (unit: m)
  std::vector<Vec2> bypass_waypoints;  ///< a route around the block: west of it, then east of it, in the bypass
  Rect2 interior;                 ///< free space inside the boundary walls
  Rect2 start_area;
  Rect2 goal_area;
  Vec2 start_xy;                  ///< a start on the axis in the middle of the start area (unit: m)
  Vec2 goal_xy;                   ///< goal fiducial centre (unit: m)
  int goal_fiducial_id = 1;
};

GapLayout gap_layout(const GapOptions& options);
std::string generate_gap(const GapOptions& options, GapLayout* layout_out = nullptr);

// ---------------------------------------------------------------------------------------------
// Scenario 3: a fork. An approach corridor along +x ends at the mouth of a narrow corridor that
// runs straight on towards the goal (the direct way, in the goal's line of sight); just before the
// mouth a wide detour turns north, runs east behind a block (out of the goal's sight for most of
// the way) and opens into the goal area at its north-west end.
//
//   y_top  +--------------+--------------------------------+--------------+
//          |              |          detour_east           |              |
//  hn + bw |  block_west  |detour_ +-----------------------+              |
//          |              | north  |     block_middle      |              |
//      ha  +--------------+        |                       |  goal_area   |
//      hn  |                       +-----------------------+              |
//          |  approach     fork ->    narrow                     goal *   |
//     -hn  |                       +-----------------------+              |
//     -ha  +-----------------------+------block_south------+--------------+
//       x_west           -dw       0                       ln      ln + goal_depth
//
// (ha, hn: half the approach's and the narrow corridor's widths; bw: --block-width; dw: --detour-width)

/// Options of `fuselab world fork`.
struct ForkOptions {
  double narrow_width_m = 1.0;      ///< clear width of the direct corridor (unit: m), CLI --narrow-width
  double narrow_length_m = 3.0;     ///< its length along +x, mouth at x = 0 (unit: m), CLI --narrow-length
  double approach_width_m = 2.0;    ///< clear width of the approach corridor west of the mouth, > --narrow-width (unit: m), CLI --approach-width
  double approach_length_m = 6.0;   ///< from the approach's west wall to the mouth, >= --detour-width + 2 (unit: m), CLI --approach-length
  double detour_width_m = 2.0;      ///< clear width of both legs of the detour, >= 1.5 (unit: m), CLI --detour-width
  double block_width_m = 1.5;       ///< block between the direct corridor's north face and the detour's east leg (unit: m), CLI --block-width
  double goal_depth_m = 4.0;        ///< depth of the goal area east of the direct corridor, >= 3 (unit: m), CLI --goal-depth
  double goal_offset_m = 2.0;       ///< goal fiducial's distance east of the direct corridor's exit, on its axis (unit: m), CLI --goal-offset
  int goal_fiducial_id = 1;         ///< id of the goal fiducial, 0..63, CLI --goal-id
  WallStyle walls;
  std::string world_name = "fork";  ///< SDF world name, CLI --name
};

/// Where things are in a fork world. The direct way's axis is y = 0; the mouth is at (0, 0).
struct ForkLayout {
  Rect2 approach;        ///< the approach corridor, x from its west wall to the mouth (unit: m)
  Rect2 narrow;          ///< the direct corridor (unit: m)
  Rect2 detour_north;    ///< the detour's north leg, rising from the approach's north side just before the mouth (unit: m)
  Rect2 detour_east;     ///< the detour's east leg, north of the block, from the north leg to the goal area (unit: m)
  Rect2 block_middle;    ///< the block between the direct corridor and the detour's east leg (unit: m)
  Rect2 block_south;     ///< the block between the direct corridor and the south wall (unit: m)
  Rect2 block_west;      ///< the solid north of the approach and west of the detour's north leg (unit: m)
  Rect2 goal_area;       ///< open area east of the direct corridor, the full height of the world (unit: m)
  Rect2 interior;        ///< free space inside the boundary walls (unit: m)
  Vec2 start_xy;         ///< the demonstrations' start: on the axis, 1 m from the approach's west wall (unit: m)
  Vec2 fork_xy;          ///< on the axis under the middle of the detour's north leg, where the two ways part (unit: m)
  std::vector<Vec2> direct_waypoints;  ///< centre-line route from start_xy: the fork, then through the direct corridor into the goal area
  std::vector<Vec2> detour_waypoints;  ///< centre-line route from start_xy: the fork, up the north leg, along the east leg, down to the goal
  Vec2 goal_xy;          ///< goal fiducial centre (unit: m)
  int goal_fiducial_id = 1;
};

ForkLayout fork_layout(const ForkOptions& options);
std::string generate_fork(const ForkOptions& options, ForkLayout* layout_out = nullptr);

// ---------------------------------------------------------------------------------------------
// Benchmark arena.

/// Options of `fuselab world arena`.
struct ArenaOptions {
  double size_m = 20.0;             ///< clear side of the square arena, centred on the origin (unit: m), CLI --size
  int obstacles = 100;              ///< number of obstacles, CLI --obstacles
  std::uint64_t seed = 1;           ///< placement seed, CLI --seed
  double box_min_m = 0.2;           ///< box side range (unit: m), CLI --box-min
  double box_max_m = 0.4;           ///< (unit: m), CLI --box-max
  double cylinder_min_m = 0.1;      ///< cylinder radius range (unit: m), CLI --cylinder-min
  double cylinder_max_m = 0.2;      ///< (unit: m), CLI --cylinder-max
  double clearance_m = 0.1;         ///< minimum gap between obstacles' bounding circles and walls (unit: m), CLI --clearance
  double keep_clear_radius_m = 1.0; ///< disc around the origin left free for a robot (unit: m), CLI --keep-clear
  WallStyle walls;
  std::string world_name = "arena";  ///< SDF world name, CLI --name
};

/// One placed obstacle.
struct ArenaObstacle {
  bool is_box = true;
  Vec2 xy;                  ///< centre (unit: m)
  double yaw_rad = 0.0;     ///< boxes only (unit: rad)
  double size_x_m = 0.0;    ///< box side along its x (unit: m)
  double size_y_m = 0.0;    ///< box side along its y (unit: m)
  double radius_m = 0.0;    ///< cylinder radius (unit: m)
  double bounding_radius_m() const;  ///< radius of the obstacle's bounding circle (unit: m)
};

struct ArenaLayout {
  Rect2 interior;
  std::vector<ArenaObstacle> obstacles;
};

/// Places the obstacles (seeded, rejection sampling without overlaps); throws InputError
/// ("--obstacles") when they do not fit.
ArenaLayout arena_layout(const ArenaOptions& options);
/// SDF text: the boundary walls, then one static model "obstacles" whose single link holds every
/// obstacle as a collision (and visual) "obstacle_I" posed in the link frame (one model per obstacle
/// would cost libsdformat ~2.5 MB each).
std::string generate_arena(const ArenaOptions& options, ArenaLayout* layout_out = nullptr);

}  // namespace fuselab
