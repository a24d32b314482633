// World generators: layouts computed by hand, generated SDF reloaded and measured, committed
// scenario worlds equal to the generators' output, bad options rejected with the flag named.
#include "world/generators.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>

#include "core/error.h"
#include "core/files.h"
#include "world/sdf_loader.h"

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
  try {
    arena_layout(o);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "--obstacles");
    EXPECT_NE(e.message().find("placed only"), std::string::npos) << e.what();
  }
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
    try {
      c.run();
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), c.flag) << e.what();
      EXPECT_EQ(e.line(), 0);
    }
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
