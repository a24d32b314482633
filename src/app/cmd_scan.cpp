// fuselab scan WORLD.sdf --pose X,Y,YAW_DEG [--json]: one laser scan, the fiducials and the sonar, no stepping.
#include <iostream>

#include "app/commands.h"
#include "app/common.h"
#include "core/error.h"
#include "sensors/scan_report.h"

namespace fuselab::app {

void register_scan(CLI::App& app, Action& action) {
  CLI::App* c = app.add_subcommand("scan", "one laser scan, fiducials and sonar from a pose, without stepping");
  static std::string world, pose;
  static bool json = false;
  static RobotOptions ro;
  c->add_option("world", world, "SDF world")->required();
  c->add_option("--pose", pose, "robot pose X,Y,YAW_DEG in the world")->required();
  c->add_flag("--json", json, "print JSON");
  ro.add_to(*c);
  c->callback([&action] {
    action = [] {
      const Pose2 p = parse_pose(pose, "--pose");
      Loaded in = load_inputs(world, ro);
      if (!in.world.bounds().contains_xy(p.x, p.y)) throw InputError("--pose", 0, "the pose is outside the world's bounds");
      Simulation sim(in.world, in.robot, in.config, p, ro.seed);
      sim.sense_now();
      const Perception& s = sim.perception();
      if (json) std::cout << scan_json(s.laser, s.fiducials, s.sonar).dump(2) << "\n";
      else std::cout << scan_table(s.laser, s.fiducials, s.sonar);
      return 0;
    };
  });
}

}  // namespace fuselab::app
