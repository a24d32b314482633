// fuselab scan WORLD.sdf --pose X,Y,YAW_DEG [--json]: one laser scan, the fiducials and the sonar, no stepping.
#include <iostream>

#include <memory>

#include "app/commands.h"
#include "app/common.h"
#include "core/error.h"
#include "sensors/scan_report.h"

namespace fuselab::app {

namespace {

struct ScanOptions {
  std::string world, pose;
  bool json = false;
  RobotOptions ro;
};

int run_scan(const ScanOptions& o) {
  const Pose2 p = parse_pose(o.pose, "--pose");
  Loaded in = load_inputs(o.world, o.ro);
  if (!in.world.bounds().contains_xy(p.x, p.y)) throw InputError("--pose", 0, "the pose is outside the world's bounds");
  Simulation sim(in.world, in.robot, in.config, p, o.ro.seed);
  sim.sense_now();
  const Perception& s = sim.perception();
  if (o.json) std::cout << scan_json(s.laser, s.fiducials, s.sonar).dump(2) << "\n";
  else std::cout << scan_table(s.laser, s.fiducials, s.sonar);
  return 0;
}

}  // namespace

void register_scan(CLI::App& app, Action& action) {
  auto o = std::make_shared<ScanOptions>();
  CLI::App* c = app.add_subcommand("scan", "one laser scan, fiducials and sonar from a pose, without stepping");
  c->add_option("world", o->world, "SDF world")->required();
  c->add_option("--pose", o->pose, "robot pose X,Y,YAW_DEG in the world")->required();
  c->add_flag("--json", o->json, "print JSON");
  o->ro.add_to(*c);
  c->callback([&action, o] {
    action = [o] { return run_scan(*o); };
  });
}

}  // namespace fuselab::app
