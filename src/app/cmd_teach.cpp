// fuselab teach EXPERIMENT.yaml --demo NAME [--teacher ID] [--out DIR] [--port N] [--bind ADDR]
//               [--speed X] [--duration S] [--camera]: a person drives the demonstration from a web page.
#include <memory>

#include "app/commands.h"
#include "app/common.h"
#include "core/error.h"
#include "web/compare.h"
#include "web/teach.h"

namespace fuselab::app {

void register_teach(CLI::App& app, Action& action) {
  CLI::App* c = app.add_subcommand("teach", "serve a web page where a person drives a demonstration, then learn and validate");
  auto o = std::make_shared<web::TeachOptions>();
  auto compare = std::make_shared<std::string>();
  c->add_option("experiment", o->experiment, "experiment YAML");
  c->add_option("--demo", o->demo, "demonstration name (its start, world and duration)");
  c->add_option("--compare", *compare, "instead of serving: every try in DIR side by side, DIR/teachers.csv and teachers.png");
  c->add_option("--teacher", o->teacher, "who drives: 1 to 64 of A-Z a-z 0-9 _ - (default anonymous)");
  c->add_option("--out", o->out, "folder the tries are added to: OUT/TEACHER/DEMO-N/ (default runs/teach)");
  c->add_option("--port", o->port, "TCP port, 0 for any free one (default 8765)");
  c->add_option("--bind", o->bind, "address to listen on (default 127.0.0.1; any other gets a warning)");
  c->add_option("--speed", o->speed, "simulated seconds per wall second while driving (default 1)");
  c->add_option("--duration", o->duration_s, "longest drive in simulated seconds (default: the demonstration's max_duration_s)");
  add_no_cache_flag(*c);
  c->add_flag("--camera", o->camera, "also send the PTZ camera's frames (camera identification mode)");
  c->add_option("--robot", o->robot, "robot URDF (default: the robot config's urdf)");
  c->add_option("--robot-config", o->robot_config, "robot config YAML (default: the experiment's, else config/pioneer3dx.yaml)");
  c->callback([&action, c, o, compare] {
    o->duration_given = c->count("--duration") > 0;
    action = [o, compare] {
      if (!compare->empty()) return web::run_compare(*compare);
      if (o->experiment.empty()) throw InputError("teach", 0, "an experiment YAML is required (or --compare DIR)");
      if (o->demo.empty()) throw InputError("--demo", 0, "required: the demonstration to drive");
      return web::run_teach(*o);
    };
  });
}

}  // namespace fuselab::app
