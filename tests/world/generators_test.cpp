// World generators: layouts computed by hand, generated SDF reloaded and measured, committed
// scenario worlds equal to the generators' output, bad options rejected with the flag named.
#include "world/generators.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

#include "core/error.h"
#include "core/files.h"
#include "world/sdf_loader.h"
#include "support/expect_input_error.h"

namespace fuselab {
namespace {

const std::string kWorlds = FUSELAB_SOURCE_DIR "/worlds";

/// World-frame box of a model's single box or cylinder collision, z ignored (unit: m).
struct Box2 {
  double x0, x1, y0, y1;
};
Box2 footprint(const ModelDesc& m) {
  const Aabb a = geometry_aabb(m.links.at(0).collisions.at(0).geometry,
                               m.X_WM * m.links[0].X_ML * m.links[0].collisions[0].X_LC);
  return {a.min.x(), a.max.x(), a.min.y(), a.max.y()};
}

std::map<std::string, const ModelDesc*> by_name(const WorldDesc& w) {
  std::map<std::string, const ModelDesc*> m;
  for (const auto& x : w.models) m[x.name] = &x;
  return m;
}

constexpr double kTol = 1e-12;  // sums of round-tripped decimals

TEST(Corridors, DefaultLayoutNumbers) {
  const CorridorsLayout L = corridors_layout(CorridorsOptions{});
  ASSERT_EQ(L.corridors.size(), 3u);
  // Centre lines 3 m apart, centred on y = 0; widths narrow, medium, wide.
  const double y[3] = {-3, 0, 3}, w[3] = {0.7, 1.2, 2.0};
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(L.corridors[i].y_m, y[i]);
    EXPECT_EQ(L.corridors[i].width_m, w[i]);
    EXPECT_EQ(L.corridors[i].x_begin_m, 0.0);
    EXPECT_EQ(L.corridors[i].x_end_m, 5.0);
  }
  // Interior half-height: the wide corridor's outer face (3 + 1) plus one 0.1 m wall.
  EXPECT_NEAR(L.interior.y_max_m, 4.1, kTol);
  EXPECT_NEAR(L.interior.y_min_m, -4.1, kTol);
  EXPECT_EQ(L.interior.x_min_m, -4.0);
  EXPECT_EQ(L.interior.x_max_m, 9.0);
  EXPECT_EQ(L.start_area.x_max_m, 0.0);
  EXPECT_EQ(L.goal_area.x_min_m, 5.0);
  EXPECT_EQ(L.middle_index, 1);
  EXPECT_EQ(L.goal_xy, Vec2(7.0, 0.0));
  EXPECT_EQ(L.goal_fiducial_id, 1);
}

TEST(Corridors, GeneratedWorldReloadsToTheSameLayout) {
  CorridorsLayout L;
  const std::string sdf = generate_corridors(CorridorsOptions{}, &L);
  const WorldDesc w = parse_sdf_world(sdf, "corridors.sdf");
  const auto m = by_name(w);
  // ground, 4 boundary walls, 4 blocks, 1 fiducial
  EXPECT_EQ(w.models.size(), 10u);
  ASSERT_TRUE(m.count("ground_plane"));
  EXPECT_TRUE(m.at("ground_plane")->is_ground());
  for (std::size_t i = 0; i < L.corridors.size(); ++i) {
    SCOPED_TRACE(i);
    const Box2 below = footprint(*m.at("block_" + std::to_string(i)));
    const Box2 above = footprint(*m.at("block_" + std::to_string(i + 1)));
    // Clear width, wall face to wall face, and the centre line between the faces.
    EXPECT_NEAR(above.y0 - below.y1, L.corridors[i].width_m, kTol);
    EXPECT_NEAR((above.y0 + below.y1) / 2, L.corridors[i].y_m, kTol);
    EXPECT_NEAR(below.x0, 0.0, kTol);
    EXPECT_NEAR(below.x1, 5.0, kTol);
    // Neighbouring corridors are at least 2.5 m apart (solid between them).
    if (i + 1 < L.corridors.size()) {
      EXPECT_GE(L.corridors[i + 1].y_m - L.corridors[i].y_m, 2.5);
    }
  }
  // The outer blocks reach the boundary walls: no channel around the corridors.
  EXPECT_NEAR(footprint(*m.at("block_0")).y0, footprint(*m.at("wall_south")).y1, kTol);
  EXPECT_NEAR(footprint(*m.at("block_3")).y1, footprint(*m.at("wall_north")).y0, kTol);
  // Boundary walls' inner faces are the interior.
  EXPECT_NEAR(footprint(*m.at("wall_west")).x1, L.interior.x_min_m, kTol);
  EXPECT_NEAR(footprint(*m.at("wall_east")).x0, L.interior.x_max_m, kTol);
  EXPECT_NEAR(footprint(*m.at("wall_south")).y1, L.interior.y_min_m, kTol);
  EXPECT_NEAR(footprint(*m.at("wall_north")).y0, L.interior.y_max_m, kTol);
  // Start and goal areas at least 4 m deep.
  EXPECT_GE(L.start_area.x_max_m - L.start_area.x_min_m, 4.0);
  EXPECT_GE(L.goal_area.x_max_m - L.goal_area.x_min_m, 4.0);
  // The goal fiducial: id 1, an upright retro-reflective cylinder r 0.1 m, 0.6 m tall, on the floor.
  const int fi = w.find_fiducial(1);
  ASSERT_GE(fi, 0);
  const ModelDesc& f = w.models[static_cast<std::size_t>(fi)];
  EXPECT_EQ(f.name, "goal_fiducial");
  EXPECT_TRUE(f.is_static);
  const CollisionDesc& fc = f.links[0].collisions[0];
  EXPECT_EQ(fc.geometry.type, GeometryType::kCylinder);
  EXPECT_EQ(fc.geometry.radius, 0.1);
  EXPECT_EQ(fc.geometry.length, 0.6);
  EXPECT_EQ(fc.laser_retro, 1.0);
  EXPECT_EQ(f.X_WM.translation(), Eigen::Vector3d(7.0, 0.0, 0.3));
  EXPECT_TRUE(L.goal_area.contains(L.goal_xy));
  // Walls and blocks are not bright.
  EXPECT_EQ(m.at("block_1")->links[0].collisions[0].laser_retro, 0.0);
  EXPECT_EQ(m.at("wall_north")->links[0].collisions[0].geometry.box_size.z(), 0.5);
}

TEST(Corridors, LayoutCommentNearTheTop) {
  const std::string sdf = generate_corridors(CorridorsOptions{});
  const auto comment = sdf.find("<!-- fuselab-layout");
  const auto root = sdf.find("<sdf ");
  ASSERT_NE(comment, std::string::npos);
  EXPECT_LT(comment, root);
  EXPECT_NE(sdf.find("corridor 0: y_m=-3 width_m=0.7 x_begin_m=0 x_end_m=5\n"), std::string::npos);
  EXPECT_NE(sdf.find("corridor 1: y_m=0 width_m=1.2 x_begin_m=0 x_end_m=5\n"), std::string::npos);
  EXPECT_NE(sdf.find("corridor 2: y_m=3 width_m=2 x_begin_m=0 x_end_m=5\n"), std::string::npos);
  EXPECT_NE(sdf.find("goal: x_m=7 y_m=0 fiducial_id=1"), std::string::npos);
}

TEST(Corridors, CustomWidthsAndNumbersRoundTrip) {
  CorridorsOptions o;
  o.widths_m = {0.7, 0.1 + 0.2, 1.0 / 3.0, 1.45};  // numbers with no short decimal form
  o.length_m = 6.5;
  o.goal_fiducial_id = 63;
  CorridorsLayout L;
  const WorldDesc w = parse_sdf_world(generate_corridors(o, &L), "c.sdf");
  const auto m = by_name(w);
  EXPECT_EQ(L.middle_index, 2);
  for (std::size_t i = 0; i < o.widths_m.size(); ++i) {
    const Box2 below = footprint(*m.at("block_" + std::to_string(i)));
    const Box2 above = footprint(*m.at("block_" + std::to_string(i + 1)));
    EXPECT_NEAR(above.y0 - below.y1, o.widths_m[i], kTol);
  }
  const int fi = w.find_fiducial(63);
  ASSERT_GE(fi, 0);
  // Written in shortest round-trip form: the pose reads back bit for bit.
  EXPECT_EQ(w.models[static_cast<std::size_t>(fi)].X_WM.translation().x(), L.goal_xy.x);
  EXPECT_EQ(w.models[static_cast<std::size_t>(fi)].X_WM.translation().y(), L.goal_xy.y);
}

TEST(Gap, DefaultLayoutNumbers) {
  const GapLayout L = gap_layout(GapOptions{});
  EXPECT_EQ(L.mouth_xy, Vec2(0, 0));
  EXPECT_EQ(L.exit_xy, Vec2(4, 0));
  EXPECT_EQ(L.gap_width_m, 1.0);
  // Block 2 m either side of the gap's faces at y = ±0.5; bypass 3 m north of it.
  EXPECT_EQ(L.block.y_min_m, -2.5);
  EXPECT_EQ(L.block.y_max_m, 2.5);
  EXPECT_EQ(L.bypass.y_min_m, 2.5);
  EXPECT_EQ(L.bypass.y_max_m, 5.5);
  EXPECT_EQ(L.interior.y_min_m, -2.5);  // closed to the south
  EXPECT_EQ(L.interior.y_max_m, 5.5);
  EXPECT_EQ(L.interior.x_min_m, -4.0);
  EXPECT_EQ(L.interior.x_max_m, 8.0);
  EXPECT_EQ(L.goal_xy, Vec2(6, 0));
  EXPECT_EQ(L.start_xy, Vec2(-2, 0));
  ASSERT_EQ(L.bypass_waypoints.size(), 2u);
  EXPECT_EQ(L.bypass_waypoints[0], Vec2(-1, 4));
  EXPECT_EQ(L.bypass_waypoints[1], Vec2(5, 4));
  for (const auto& p : L.bypass_waypoints) EXPECT_FALSE(L.block.contains(p));
}

TEST(Gap, GeneratedWorldReloadsToTheSameLayout) {
  GapLayout L;
  const WorldDesc w = parse_sdf_world(generate_gap(GapOptions{}, &L), "gap.sdf");
  const auto m = by_name(w);
  EXPECT_EQ(w.models.size(), 8u);  // ground, 4 walls, 2 blocks, fiducial
  const Box2 s = footprint(*m.at("block_south")), n = footprint(*m.at("block_north"));
  EXPECT_NEAR(n.y0 - s.y1, L.gap_width_m, kTol);
  EXPECT_NEAR((n.y0 + s.y1) / 2, L.mouth_xy.y, kTol);
  EXPECT_NEAR(s.x0, L.mouth_xy.x, kTol);
  EXPECT_NEAR(s.x1, L.exit_xy.x, kTol);
  EXPECT_NEAR(n.x1 - n.x0, 4.0, kTol);
  // Bypass: clear between the block's north face and the north wall, at least 2.5 m.
  const Box2 north_wall = footprint(*m.at("wall_north"));
  EXPECT_NEAR(north_wall.y0 - n.y1, 3.0, kTol);
  EXPECT_GE(north_wall.y0 - n.y1, 2.5);
  // Closed to the south: the south block touches the south wall.
  EXPECT_NEAR(footprint(*m.at("wall_south")).y1, s.y0, kTol);
  const int fi = w.find_fiducial(L.goal_fiducial_id);
  ASSERT_GE(fi, 0);
  EXPECT_EQ(w.models[static_cast<std::size_t>(fi)].X_WM.translation(), Eigen::Vector3d(6, 0, 0.3));
}

TEST(Fork, DefaultLayoutNumbers) {
  const ForkLayout L = fork_layout(ForkOptions{});
  // Defaults: narrow 1.0 m x 3 m, approach 2.0 m wide and 6 m long, detour 2.0 m, block 1.5 m,
  // goal area 4 m deep with the goal 2 m east of the narrow exit. Top of the world:
  // 0.5 (narrow half width) + 1.5 (block) + 2.0 (detour) = 4.
  auto expect_rect = [](const Rect2& r, double x0, double x1, double y0, double y1) {
    EXPECT_EQ(r.x_min_m, x0);
    EXPECT_EQ(r.x_max_m, x1);
    EXPECT_EQ(r.y_min_m, y0);
    EXPECT_EQ(r.y_max_m, y1);
  };
  {
    SCOPED_TRACE("approach");
    expect_rect(L.approach, -6, 0, -1, 1);
  }
  {
    SCOPED_TRACE("narrow");
    expect_rect(L.narrow, 0, 3, -0.5, 0.5);
  }
  {
    SCOPED_TRACE("detour_north");
    expect_rect(L.detour_north, -2, 0, 1, 4);
  }
  {
    SCOPED_TRACE("detour_east");
    expect_rect(L.detour_east, -2, 3, 2, 4);
  }
  {
    SCOPED_TRACE("block_middle");
    expect_rect(L.block_middle, 0, 3, 0.5, 2);
  }
  {
    SCOPED_TRACE("block_south");
    expect_rect(L.block_south, 0, 3, -1, -0.5);
  }
  {
    SCOPED_TRACE("block_west");
    expect_rect(L.block_west, -6, -2, 1, 4);
  }
  {
    SCOPED_TRACE("goal_area");
    expect_rect(L.goal_area, 3, 7, -1, 4);
  }
  {
    SCOPED_TRACE("interior");
    expect_rect(L.interior, -6, 7, -1, 4);
  }
  EXPECT_EQ(L.start_xy, Vec2(-5, 0));
  EXPECT_EQ(L.fork_xy, Vec2(-1, 0));
  EXPECT_EQ(L.goal_xy, Vec2(5, 0));
  EXPECT_EQ(L.goal_fiducial_id, 1);
  ASSERT_EQ(L.direct_waypoints.size(), 2u);
  EXPECT_EQ(L.direct_waypoints[0], Vec2(-1, 0));
  EXPECT_EQ(L.direct_waypoints[1], Vec2(4.4, 0));  // 0.6 m before the fiducial
  ASSERT_EQ(L.detour_waypoints.size(), 4u);
  EXPECT_EQ(L.detour_waypoints[0], Vec2(-1, 0));
  EXPECT_EQ(L.detour_waypoints[1], Vec2(-1, 3));  // the centre lines of both legs cross here
  EXPECT_EQ(L.detour_waypoints[2], Vec2(5, 3));
  EXPECT_EQ(L.detour_waypoints[3], Vec2(5, 0.6));  // 0.6 m north of the fiducial
}

// Does the segment a–b meet the closed rectangle r? (Liang–Barsky clipping.)
bool segment_meets(Vec2 a, Vec2 b, const Rect2& r) {
  double t0 = 0, t1 = 1;
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {a.x - r.x_min_m, r.x_max_m - a.x, a.y - r.y_min_m, r.y_max_m - a.y};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0) {
      if (q[i] < 0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0) t0 = std::max(t0, t);
    else t1 = std::min(t1, t);
    if (t0 > t1) return false;
  }
  return true;
}

TEST(Fork, RoutesStayInTheFreeSpaceAndTheDetourLosesTheGoal) {
  const ForkLayout L = fork_layout(ForkOptions{});
  const std::vector<Rect2> solid = {L.block_middle, L.block_south, L.block_west};
  const std::vector<Rect2> free = {L.approach, L.narrow, L.detour_north, L.detour_east, L.goal_area};
  // Every leg of both routes, from the start, keeps 0.3 m (more than the Pioneer's half width, 0.2 m)
  // from every block: grow the blocks by 0.3 m and test the legs against them.
  for (const auto* route : {&L.direct_waypoints, &L.detour_waypoints}) {
    Vec2 from = L.start_xy;
    for (const Vec2& to : *route) {
      for (const Rect2& b : solid) {
        const Rect2 grown{b.x_min_m - 0.3, b.x_max_m + 0.3, b.y_min_m - 0.3, b.y_max_m + 0.3};
        EXPECT_FALSE(segment_meets(from, to, grown)) << "(" << from.x << ", " << from.y << ") -> (" << to.x << ", " << to.y << ")";
      }
      from = to;
    }
  }
  // The free rectangles and the blocks tile the interior: their areas add up to the interior's
  // (13 x 5 = 65 m²), counting the detour's legs' common square (2 x 2 at x -2..0, y 2..4) once.
  auto area = [](const Rect2& r) { return (r.x_max_m - r.x_min_m) * (r.y_max_m - r.y_min_m); };
  double sum = 0;
  for (const Rect2& r : solid) sum += area(r);
  for (const Rect2& r : free) sum += area(r);
  EXPECT_NEAR(sum - 4.0, 65.0, kTol);
  // Line of sight to the goal: clear from the fork along the axis (through the narrow corridor), and
  // through block_middle from the detour's north leg and from the east leg's west part (x <= 2: at
  // y = 3, the ray to (5, 0) crosses the block's top y = 2 at x + (5 - x)/3 <= 3).
  for (const Rect2& b : solid) EXPECT_FALSE(segment_meets(L.fork_xy, L.goal_xy, b));
  for (const Vec2 p : {Vec2(-1, 1.5), Vec2(-1, 3), Vec2(0, 3), Vec2(1, 3), Vec2(2, 3), Vec2(1, 2.2)})
    EXPECT_TRUE(segment_meets(p, L.goal_xy, L.block_middle)) << p.x << ", " << p.y;
  // Out of block_middle's shadow east of x = 2 at y = 3 (the detour's last stretch sees the goal).
  EXPECT_FALSE(segment_meets(Vec2(2.5, 3), L.goal_xy, L.block_middle));
}

TEST(Fork, GeneratedWorldReloadsToTheSameLayout) {
  ForkLayout L;
  const WorldDesc w = parse_sdf_world(generate_fork(ForkOptions{}, &L), "fork.sdf");
  const auto m = by_name(w);
  EXPECT_EQ(w.models.size(), 9u);  // ground, 4 walls, 3 blocks, fiducial
  const Box2 mid = footprint(*m.at("block_middle")), south = footprint(*m.at("block_south")),
             west = footprint(*m.at("block_west"));
  const Box2 wn = footprint(*m.at("wall_north")), ws = footprint(*m.at("wall_south")), ww = footprint(*m.at("wall_west")),
             we = footprint(*m.at("wall_east"));
  // Clear widths, face to face: the narrow corridor 1.0, the approach 2.0, the detour's north leg
  // (between block_west and block_middle's west face) 2.0, its east leg (block_middle to the north wall) 2.0.
  EXPECT_NEAR(mid.y0 - south.y1, 1.0, kTol);
  EXPECT_NEAR(west.y0 - ws.y1, 2.0, kTol);
  EXPECT_NEAR(mid.x0 - west.x1, 2.0, kTol);
  EXPECT_NEAR(wn.y0 - mid.y1, 2.0, kTol);
  // The narrow corridor: 3 m from the mouth at x = 0, centred on y = 0.
  EXPECT_NEAR(mid.x0, 0.0, kTol);
  EXPECT_NEAR(mid.x1, 3.0, kTol);
  EXPECT_NEAR(south.x0, 0.0, kTol);
  EXPECT_NEAR(south.x1, 3.0, kTol);
  EXPECT_NEAR((mid.y0 + south.y1) / 2, 0.0, kTol);
  // Closed around: block_south on the south wall, block_west on the west and north walls.
  EXPECT_NEAR(south.y0, ws.y1, kTol);
  EXPECT_NEAR(west.x0, ww.x1, kTol);
  EXPECT_NEAR(west.y1, wn.y0, kTol);
  // The goal area: 4 m from the narrow exit to the east wall.
  EXPECT_NEAR(we.x0 - mid.x1, 4.0, kTol);
  const int fi = w.find_fiducial(1);
  ASSERT_GE(fi, 0);
  EXPECT_EQ(w.models[static_cast<std::size_t>(fi)].X_WM.translation(), Eigen::Vector3d(5, 0, 0.3));
  EXPECT_EQ(w.name, "fork");
}

TEST(Fork, LayoutCommentAndCustomOptions) {
  ForkOptions o;
  o.narrow_width_m = 0.9;
  o.narrow_length_m = 4.0;
  o.detour_width_m = 2.5;
  o.goal_offset_m = 1.5;
  o.goal_fiducial_id = 7;
  ForkLayout L;
  const std::string sdf = generate_fork(o, &L);
  EXPECT_LT(sdf.find("<!-- fuselab-layout"), sdf.find("<sdf "));
  // y_top = 0.45 + 1.5 + 2.5 = 4.45; the east leg from 4.45 - 2.5 = 1.95; goal at 4 + 1.5.
  EXPECT_NE(sdf.find("narrow: x_min_m=0 x_max_m=4 y_min_m=-0.45 y_max_m=0.45\n"), std::string::npos);
  EXPECT_NE(sdf.find("detour_east: x_min_m=-2.5 x_max_m=4 y_min_m=1.9500000000000002 y_max_m=4.45\n"), std::string::npos)
      << sdf.substr(0, 1200);
  EXPECT_NE(sdf.find("goal: x_m=5.5 y_m=0 fiducial_id=7\n"), std::string::npos);
  EXPECT_EQ(L.fork_xy, Vec2(-1.25, 0));
  const WorldDesc w = parse_sdf_world(sdf, "f.sdf");
  EXPECT_GE(w.find_fiducial(7), 0);
}

TEST(Fork, BadOptionsNameTheFlag) {
  struct Case {
    const char* flag;
    std::function<void(ForkOptions&)> set;
  };
  const std::vector<Case> cases = {
      {"--narrow-width", [](ForkOptions& o) { o.narrow_width_m = 0; }},
      {"--narrow-length", [](ForkOptions& o) { o.narrow_length_m = -1; }},
      {"--approach-width", [](ForkOptions& o) { o.approach_width_m = 1.0; }},  // not wider than the 1.0 m narrow corridor
      {"--approach-length", [](ForkOptions& o) { o.approach_length_m = 3.9; }},  // < detour 2 + 2
      {"--detour-width", [](ForkOptions& o) { o.detour_width_m = 1.4; }},
      {"--block-width", [](ForkOptions& o) { o.block_width_m = 0.5; }},  // 0.5 + 0.5 does not reach past the approach's 1.0
      {"--block-width", [](ForkOptions& o) { o.block_width_m = NAN; }},
      {"--goal-depth", [](ForkOptions& o) { o.goal_depth_m = 2.9; }},
      {"--goal-offset", [](ForkOptions& o) { o.goal_offset_m = 3.95; }},
      {"--goal-id", [](ForkOptions& o) { o.goal_fiducial_id = 64; }},
      {"--wall-height", [](ForkOptions& o) { o.walls.height_m = 0; }},
      {"--name", [](ForkOptions& o) { o.world_name = ""; }},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.flag);
    ForkOptions o;
    c.set(o);
    EXPECT_INPUT_ERROR(fork_layout(o), c.flag, 0, "");
  }
  // The limits themselves are allowed.
  ForkOptions o;
  o.approach_length_m = 4.0;
  o.detour_width_m = 2.0;
  o.goal_depth_m = 3.0;
  o.goal_offset_m = 1.5;
  EXPECT_NO_THROW(fork_layout(o));
}

TEST(CommittedWorlds, Scenario3IsTheForkGeneratorsDefaultOutput) {
  ForkOptions f;
  f.world_name = "scenario3";
  EXPECT_TRUE(read_file(kWorlds + "/scenario3.sdf") == generate_fork(f)) << "worlds/scenario3.sdf is stale";
  const WorldDesc w = load_sdf_world(kWorlds + "/scenario3.sdf");
  EXPECT_EQ(w.name, "scenario3");
  EXPECT_EQ(w.models.size(), 9u);
  EXPECT_GE(w.find_fiducial(1), 0);
}

TEST(Arena, ObstaclesDoNotOverlapAndStayInside) {
  ArenaOptions o;  // 20 m, 100 obstacles, seed 1
  ArenaLayout L;
  const WorldDesc w = parse_sdf_world(generate_arena(o, &L), "arena.sdf");
  ASSERT_EQ(L.obstacles.size(), 100u);
  EXPECT_EQ(w.models.size(), 6u);  // ground, 4 walls, one model holding the obstacles
  const ModelDesc& obs = *by_name(w).at("obstacles");
  EXPECT_TRUE(obs.is_static);
  ASSERT_EQ(obs.links.size(), 1u);
  ASSERT_EQ(obs.links[0].collisions.size(), 100u);
  int boxes = 0;
  std::vector<std::pair<Vec2, double>> circles;  // from the reloaded geometry
  for (std::size_t i = 0; i < 100; ++i) {
    const CollisionDesc& c = obs.links[0].collisions[i];
    EXPECT_EQ(c.name, "obstacle_" + std::to_string(i));
    const Geometry& g = c.geometry;
    const Eigen::Vector3d p = (obs.X_WM * obs.links[0].X_ML * c.X_LC).translation();
    const double r = g.type == GeometryType::kBox ? std::hypot(g.box_size.x(), g.box_size.y()) / 2 : g.radius;
    boxes += g.type == GeometryType::kBox;
    EXPECT_EQ(p.z(), 0.25);
    // The layout and the file agree (numbers written in round-trip form).
    EXPECT_EQ(p.x(), L.obstacles[i].xy.x);
    EXPECT_EQ(p.y(), L.obstacles[i].xy.y);
    EXPECT_EQ(r, L.obstacles[i].bounding_radius_m());
    circles.push_back({{p.x(), p.y()}, r});
  }
  EXPECT_GT(boxes, 20);
  EXPECT_LT(boxes, 80);
  for (std::size_t i = 0; i < circles.size(); ++i) {
    const auto& [c, r] = circles[i];
    EXPECT_LE(std::abs(c.x) + r + o.clearance_m, 10.0 + 1e-9);
    EXPECT_LE(std::abs(c.y) + r + o.clearance_m, 10.0 + 1e-9);
    EXPECT_GE(c.norm(), o.keep_clear_radius_m + r - 1e-9);
    for (std::size_t j = 0; j < i; ++j)
      EXPECT_GE((c - circles[j].first).norm(), r + circles[j].second + o.clearance_m - 1e-9) << i << " " << j;
  }
}

TEST(Arena, SeededAndDeterministic) {
  ArenaOptions a;
  a.obstacles = 10;
  const std::string s1 = generate_arena(a), s2 = generate_arena(a);
  EXPECT_EQ(s1, s2);
  a.seed = 2;
  EXPECT_NE(generate_arena(a), s1);
}

TEST(Arena, ThousandObstaclesFitAndTooManyIsAnError) {
  ArenaOptions o;
  o.obstacles = 1000;
  EXPECT_EQ(arena_layout(o).obstacles.size(), 1000u);
  o.obstacles = 5000;
  EXPECT_INPUT_ERROR(arena_layout(o), "--obstacles", 0, "placed only");
}

TEST(Generators, BadOptionsNameTheFlag) {
  struct Case {
    const char* flag;
    std::function<void()> run;
  };
  const std::vector<Case> cases = {
      {"--widths", [] { CorridorsOptions o; o.widths_m = {}; corridors_layout(o); }},
      {"--widths", [] { CorridorsOptions o; o.widths_m = {0.8, -1.0}; corridors_layout(o); }},
      {"--widths", [] { CorridorsOptions o; o.widths_m = {0.8, NAN}; corridors_layout(o); }},
      {"--length", [] { CorridorsOptions o; o.length_m = 0; corridors_layout(o); }},
      {"--spacing", [] { CorridorsOptions o; o.spacing_m = 2.4; corridors_layout(o); }},
      {"--spacing", [] { CorridorsOptions o; o.widths_m = {2.9, 3.0}; corridors_layout(o); }},  // 0.05 m between
      {"--start-depth", [] { CorridorsOptions o; o.start_depth_m = 3.9; corridors_layout(o); }},
      {"--goal-depth", [] { CorridorsOptions o; o.goal_depth_m = 3; corridors_layout(o); }},
      {"--goal-offset", [] { CorridorsOptions o; o.goal_offset_m = 4; corridors_layout(o); }},
      {"--goal-id", [] { CorridorsOptions o; o.goal_fiducial_id = 64; corridors_layout(o); }},
      {"--wall-thickness", [] { CorridorsOptions o; o.walls.thickness_m = -0.1; corridors_layout(o); }},
      {"--name", [] { CorridorsOptions o; o.world_name = "a<b"; corridors_layout(o); }},
      {"--gap-width", [] { GapOptions o; o.gap_width_m = 0; gap_layout(o); }},
      {"--bypass-width", [] { GapOptions o; o.bypass_width_m = 2.0; gap_layout(o); }},
      {"--goal-id", [] { GapOptions o; o.goal_fiducial_id = -1; gap_layout(o); }},
      {"--size", [] { ArenaOptions o; o.size_m = -20; arena_layout(o); }},
      {"--obstacles", [] { ArenaOptions o; o.obstacles = -1; arena_layout(o); }},
      {"--box-max", [] { ArenaOptions o; o.box_max_m = 0.1; arena_layout(o); }},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.flag);
    EXPECT_INPUT_ERROR(c.run(), c.flag, 0, "");
  }
}

TEST(CommittedWorlds, AreTheGeneratorsDefaultOutputAndLoad) {
  // Defaults but for the world names.
  GapOptions g;
  g.world_name = "scenario2";
  CorridorsOptions c;
  c.world_name = "scenario1";
  ArenaOptions a;
  a.world_name = "arena100";
  // (EXPECT_TRUE: a mismatch would print whole files.) Regenerate with `fuselab world ...` when a
  // generator changes on purpose.
  EXPECT_TRUE(read_file(kWorlds + "/scenario1.sdf") == generate_corridors(c)) << "worlds/scenario1.sdf is stale";
  EXPECT_TRUE(read_file(kWorlds + "/scenario2.sdf") == generate_gap(g)) << "worlds/scenario2.sdf is stale";
  EXPECT_TRUE(read_file(kWorlds + "/arena100.sdf") == generate_arena(a)) << "worlds/arena100.sdf is stale";
  for (const char* name : {"scenario1", "scenario2", "arena100"}) {
    SCOPED_TRACE(name);
    const WorldDesc w = load_sdf_world(kWorlds + "/" + name + ".sdf");
    EXPECT_EQ(w.name, name);
    EXPECT_GT(w.models.size(), 5u);
  }
}

}  // namespace
}  // namespace fuselab
