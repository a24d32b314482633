// fuselab world corridors|gap|fork|arena [options] --out FILE.sdf
#include <sstream>

#include <memory>

#include "app/commands.h"
#include "app/common.h"
#include "core/error.h"
#include "core/files.h"
#include "core/format.h"
#include "world/generators.h"

namespace fuselab::app {

namespace {

// What the `world` subcommands write: one generator's options and the output file.
struct WorldOptions {
  std::string out, widths, name;
  CorridorsOptions co;
  GapOptions go;
  ForkOptions fo;
  ArenaOptions ao;
};

}  // namespace

void register_world(CLI::App& app, Action& action) {
  CLI::App* w = app.add_subcommand("world", "write a generated SDF world (the paper's corridors, the gap, the fork, an arena)");
  w->require_subcommand(1);
  auto o = std::make_shared<WorldOptions>();

  CLI::App* c = w->add_subcommand("corridors", "parallel corridors along +x from a start area to a goal (scenario 1)");
  c->add_option("--widths", o->widths, "clear widths, wall face to wall face, south to north (m), default 0.7,1.2,2.0");
  c->add_option("--length", o->co.length_m, "corridor length (m)");
  c->add_option("--spacing", o->co.spacing_m, "distance between corridor centre lines (m)");
  c->add_option("--start-depth", o->co.start_depth_m, "depth of the start area west of the corridors (m)");
  c->add_option("--goal-depth", o->co.goal_depth_m, "depth of the goal area east of the corridors (m)");
  c->add_option("--goal-offset", o->co.goal_offset_m, "goal east of the exits (m)");
  c->add_option("--goal-id", o->co.goal_fiducial_id, "goal fiducial id (0-63)");
  c->add_option("--wall-thickness", o->co.walls.thickness_m, "(m)");
  c->add_option("--wall-height", o->co.walls.height_m, "(m)");
  c->add_option("--name", o->co.world_name, "world name");
  c->add_option("--out", o->out, "output SDF file")->required();
  c->callback([&action, o] {
    action = [o] {
      if (!o->widths.empty()) o->co.widths_m = parse_number_list(o->widths, "--widths");
      write_file_atomic(o->out, generate_corridors(o->co));
      return 0;
    };
  });

  CLI::App* g = w->add_subcommand("gap", "a goal behind a narrow corridor through a block, with a way around (scenario 2)");
  g->add_option("--gap-width", o->go.gap_width_m, "clear width of the corridor through the block (m)");
  g->add_option("--gap-length", o->go.gap_length_m, "its length (m)");
  g->add_option("--block-width", o->go.block_width_m, "how far the block reaches north and south of the gap (m)");
  g->add_option("--bypass-width", o->go.bypass_width_m, "clear width of the way around (m)");
  g->add_option("--start-depth", o->go.start_depth_m, "(m)");
  g->add_option("--goal-depth", o->go.goal_depth_m, "(m)");
  g->add_option("--goal-offset", o->go.goal_offset_m, "goal east of the corridor's exit (m)");
  g->add_option("--goal-id", o->go.goal_fiducial_id, "goal fiducial id (0-63)");
  g->add_option("--wall-thickness", o->go.walls.thickness_m, "(m)");
  g->add_option("--wall-height", o->go.walls.height_m, "(m)");
  g->add_option("--name", o->go.world_name, "world name");
  g->add_option("--out", o->out, "output SDF file")->required();
  g->callback([&action, o] {
    action = [o] {
      write_file_atomic(o->out, generate_gap(o->go));
      return 0;
    };
  });

  CLI::App* f = w->add_subcommand("fork", "a narrow direct corridor to the goal and a wide detour out of its sight (scenario 3)");
  f->add_option("--narrow-width", o->fo.narrow_width_m, "clear width of the direct corridor (m)");
  f->add_option("--narrow-length", o->fo.narrow_length_m, "its length (m)");
  f->add_option("--approach-width", o->fo.approach_width_m, "clear width of the approach corridor west of the fork (m)");
  f->add_option("--approach-length", o->fo.approach_length_m, "from the approach's west wall to the direct corridor's mouth (m)");
  f->add_option("--detour-width", o->fo.detour_width_m, "clear width of the detour's legs (m)");
  f->add_option("--block-width", o->fo.block_width_m, "block between the direct corridor and the detour (m)");
  f->add_option("--goal-depth", o->fo.goal_depth_m, "depth of the goal area east of the direct corridor (m)");
  f->add_option("--goal-offset", o->fo.goal_offset_m, "goal east of the direct corridor's exit (m)");
  f->add_option("--goal-id", o->fo.goal_fiducial_id, "goal fiducial id (0-63)");
  f->add_option("--wall-thickness", o->fo.walls.thickness_m, "(m)");
  f->add_option("--wall-height", o->fo.walls.height_m, "(m)");
  f->add_option("--name", o->fo.world_name, "world name");
  f->add_option("--out", o->out, "output SDF file")->required();
  f->callback([&action, o] {
    action = [o] {
      write_file_atomic(o->out, generate_fork(o->fo));
      return 0;
    };
  });

  CLI::App* a = w->add_subcommand("arena", "a walled square with random boxes and cylinders (benchmarks)");
  a->add_option("--size", o->ao.size_m, "side of the arena (m)");
  a->add_option("--obstacles", o->ao.obstacles, "number of obstacles");
  a->add_option("--seed", o->ao.seed, "seed of their placement");
  a->add_option("--box-min", o->ao.box_min_m, "(m)");
  a->add_option("--box-max", o->ao.box_max_m, "(m)");
  a->add_option("--cylinder-min", o->ao.cylinder_min_m, "(m)");
  a->add_option("--cylinder-max", o->ao.cylinder_max_m, "(m)");
  a->add_option("--clearance", o->ao.clearance_m, "gap between obstacles (m)");
  a->add_option("--keep-clear", o->ao.keep_clear_radius_m, "free disc around the origin (m)");
  a->add_option("--wall-thickness", o->ao.walls.thickness_m, "(m)");
  a->add_option("--wall-height", o->ao.walls.height_m, "(m)");
  a->add_option("--name", o->ao.world_name, "world name");
  a->add_option("--out", o->out, "output SDF file")->required();
  a->callback([&action, o] {
    action = [o] {
      write_file_atomic(o->out, generate_arena(o->ao));
      return 0;
    };
  });
}

}  // namespace fuselab::app
