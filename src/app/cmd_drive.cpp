// fuselab drive WORLD.sdf --start X,Y,YAW_DEG (--weights a=1,b=2 | --cmd V,OMEGA | --joystick FILE)
//               [--goal X,Y,R] [--duration S] [--out DIR] [--force] [--snapshot-every S] [--snapshot-width PX]
//               [--video FILE.mp4] [--fps F]
#include <filesystem>

#include <memory>

#include "app/commands.h"
#include "app/common.h"
#include "behaviors/behavior_factory.h"
#include "behaviors/fusion.h"
#include "core/error.h"
#include "core/files.h"
#include "demo/live_joystick.h"
#include "demo/timeline_source.h"
#include "sim/outcome_json.h"
#include "sim/overhead_film.h"
#include "sim/scene_builder.h"
#include "core/format.h"
#include <cmath>
#include <cstdio>

namespace fuselab::app {

namespace {

struct DriveOptions {
  std::string world, start, weights, cmd, joystick, goal, out;
  double duration = 60.0, snapshot_every = 0.0, fps = 2.0;
  int snapshot_width = kDefaultSnapshotWidth_px;
  std::string video;
  bool force = false;
  RobotOptions ro;
};

int run_drive(const DriveOptions& o) {
  if (o.weights.empty() && o.cmd.empty() && o.joystick.empty())
    throw InputError("--weights", 0, "give one of --weights, --cmd or --joystick");
  if (!(o.duration > 0) || o.duration > 1e7) throw InputError("--duration", 0, "must be > 0 s");
  const Pose2 start_pose = parse_pose(o.start, "--start");
  std::optional<Goal> g;
  if (!o.goal.empty()) {
    const auto v = parse_numbers(o.goal, 3, "--goal", "X,Y,R");
    if (!(v[2] > 0)) throw InputError("--goal", 0, "the radius must be > 0");
    g = Goal{{v[0], v[1]}, v[2]};
  }
  std::unique_ptr<JoystickSource> source;
  std::vector<std::pair<std::string, double>> ws;
  if (!o.weights.empty()) {
    const WeightedBehaviors wb = parse_weights(o.weights, known_behavior_names(), "--weights");
    for (std::size_t i = 0; i < wb.names.size(); ++i) ws.emplace_back(wb.names[i], wb.weights[i]);
  }
  std::vector<double> fixed;
  if (!o.cmd.empty()) fixed = parse_numbers(o.cmd, 2, "--cmd", "V,OMEGA");
  set_stage("loading the inputs");
  Loaded in = load_inputs(o.world, o.ro);
  const Aabb b = in.world.bounds();
  if (!b.contains_xy(start_pose.x, start_pose.y)) throw InputError("--start", 0, "the start is outside the world's bounds");
  if (g && !b.contains_xy(g->xy_W.x, g->xy_W.y)) throw InputError("--goal", 0, "the goal is outside the world's bounds");
  if (!o.joystick.empty()) {
    if (o.joystick.rfind("/dev/", 0) == 0) {
      LiveJoystickConfig lc;
      lc.device = o.joystick;
      source = std::make_unique<LiveJoystickSource>(lc);
    } else {
      source = std::make_unique<TimelineSource>(TimelineSource::from_csv(o.joystick));
      in.files.push_back(o.joystick);
    }
  }
  if (o.snapshot_every < 0 || !std::isfinite(o.snapshot_every)) throw InputError("--snapshot-every", 0, "must be >= 0 s");
  check_film_options(FilmOptions{0.0, "", o.video, o.fps, o.snapshot_width});
  const std::string dir = o.out.empty() ? default_out("drive") : o.out;
  prepare_output_dir(dir, o.force);

  Simulation sim(in.world, in.robot, in.config, start_pose, o.ro.seed);
  for (const auto& [name, w] : ws) sim.add_behavior(make_behavior(name, YAML::Node(), "--weights"), w);
  if (!ws.empty()) {
    sim.command_controller();
    sim.set_stop_when_stalled(true);
  } else if (!fixed.empty()) {
    sim.command_fixed(fixed[0], fixed[1]);
  } else {
    sim.command_joystick(std::move(source));
  }
  if (g) sim.set_goal(*g);
  sim.set_duration(o.duration);
  sim.skip_unread_sonar();  // the outputs are the trajectory and the outcome: the ring only for a behavior that reads it
  set_stage("driving");
  if (o.snapshot_every > 0 || !o.video.empty()) {
    OverheadFilm film(in.world, FilmOptions{o.snapshot_every, dir + "/snapshots", o.video, o.fps, o.snapshot_width});
    while (sim.end_reason() == EndReason::kRunning) {
      film.tick(sim);
      sim.step();
    }
    film.finish(sim);
  } else {
    sim.run();
  }
  set_stage("writing the outputs");
  const auto prov = provenance(in.files, o.ro.seed);
  write_file_atomic(dir + "/trajectory.csv", trajectory_csv(sim.trajectory()));
  write_json(dir + "/trajectory.json", {{"provenance", prov}, {"rows", sim.trajectory().size()}});
  nlohmann::json outcome = to_json(sim.outcome());
  outcome["provenance"] = prov;
  write_json(dir + "/outcome.json", outcome);
  // leaving the world is an outcome like any other end; tipping over fails the run, its outputs kept
  if (sim.end_reason() == EndReason::kTippedOver)
    throw RunError(sim.end_message() + " (outputs written to " + dir + ")");
  return 0;
}

}  // namespace

void register_drive(CLI::App& app, Action& action) {
  auto o = std::make_shared<DriveOptions>();
  CLI::App* c = app.add_subcommand("drive", "drive the robot headless: learned weights, a fixed command or a joystick");
  c->add_option("world", o->world, "SDF world")->required();
  c->add_option("--start", o->start, "start pose X,Y,YAW_DEG of the robot frame in the world")->required();
  auto* ow = c->add_option("--weights", o->weights, "controller weights, e.g. avoid=1,wander=3.3");
  auto* oc = c->add_option("--cmd", o->cmd, "fixed command V,OMEGA (m/s, rad/s)");
  auto* oj = c->add_option("--joystick", o->joystick, "joystick CSV (t_s,axis_lin,axis_ang) or a /dev/input/js* device");
  ow->excludes(oc)->excludes(oj);
  oc->excludes(oj);
  c->add_option("--goal", o->goal, "goal disc X,Y,R (m): the run ends when the robot is inside it");
  c->add_option("--duration", o->duration, "simulated seconds at most (default 60)");
  c->add_option("--out", o->out, "output folder (default runs/drive)");
  c->add_flag("--force", o->force, "replace the contents of a non-empty --out");
  c->add_option("--snapshot-every", o->snapshot_every, "an overhead snapshot every S simulated seconds, and one at the end (DIR/snapshots/)");
  c->add_option("--snapshot-width", o->snapshot_width,
                "width of those snapshots in pixels, 100..4096 (default " + std::to_string(kDefaultSnapshotWidth_px) + ")");
  c->add_option("--video", o->video, "also write the overhead view as an H.264 MP4, a frame every 1/fps simulated s played at --fps (needs ffmpeg)");
  c->add_option("--fps", o->fps, "video frames per simulated (and played) second (default 2)");
  o->ro.add_to(*c);
  c->callback([&action, o] {
    action = [o] { return run_drive(*o); };
  });
}

}  // namespace fuselab::app
