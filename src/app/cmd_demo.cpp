// fuselab demo EXPERIMENT.yaml --demo NAME [--rep K] [--out DIR] [--seed S] [--force] [--snapshot-width PX]
//              [--video FILE.mp4] [--fps F]: record one demonstration.
#include <functional>
#include <memory>
#include <optional>

#include "app/commands.h"
#include "app/common.h"
#include "core/error.h"
#include "core/files.h"
#include "experiment/demo_output.h"
#include "experiment/runner.h"
#include "sim/overhead_film.h"

namespace fuselab::app {

namespace {

struct DemoOptions {
  std::string experiment, demo, out;
  int rep = 1;
  bool force = false;
  std::string video;
  double fps = 10.0;
  int snapshot_width = kDefaultSnapshotWidth_px;
  RobotOptions ro;
  bool seed_given = false;
};

int demo(const DemoOptions& o) {
  LoadedExperiment x = load_experiment_inputs(o.experiment, o.ro.robot_config, o.ro.robot);
  if (o.seed_given) x.experiment.seed = o.ro.seed;
  const std::size_t index = demonstration_index(x.experiment, o.demo, o.experiment);
  if (o.rep < 1 || o.rep > 1000000) throw InputError("--rep", 0, "must be >= 1");
  check_film_options(FilmOptions{0.0, "", o.video, o.fps, o.snapshot_width});
  x.snapshot_width_px = o.snapshot_width;
  const std::string dir = o.out.empty() ? default_out("demo") : o.out;
  prepare_output_dir(dir, o.force);
  set_stage("demonstrating");
  std::optional<OverheadFilm> film;
  if (!o.video.empty()) film.emplace(x.world, FilmOptions{0.0, "", o.video, o.fps, o.snapshot_width});
  const auto filming = [&film](Simulation& sim) {
    if (sim.end_reason() == EndReason::kRunning) film->tick(sim);
    else film->finish(sim);
  };
  const DemoResult r = run_demonstration(x, index, o.rep - 1, true, true,
                                         film ? std::function<void(Simulation&)>(filming) : std::function<void(Simulation&)>());
  set_stage("writing the outputs");
  write_demonstration(dir, x, r, demonstration_outcome_json(x, r));
  if (!r.arrived) throw RunError("the teacher did not reach the end of route '" + o.demo + "' (outputs written to " + dir + ")");
  return 0;
}

}  // namespace

void register_demo(CLI::App& app, Action& action) {
  CLI::App* c = app.add_subcommand("demo", "record one scripted joystick demonstration of an experiment");
  auto o = std::make_shared<DemoOptions>();
  c->add_option("experiment", o->experiment, "experiment YAML")->required();
  c->add_option("--demo", o->demo, "demonstration name")->required();
  c->add_option("--rep", o->rep, "repetition (1-based): the teacher seed of that repetition");
  c->add_option("--out", o->out, "output folder (default runs/demo)");
  c->add_flag("--force", o->force, "replace the contents of a non-empty --out");
  c->add_option("--snapshot-width", o->snapshot_width,
                "width of snapshot.png in pixels, 100..4096 (default " + std::to_string(kDefaultSnapshotWidth_px) + ")");
  c->add_option("--video", o->video, "also write the demonstration's overhead view as an H.264 MP4 (needs ffmpeg)");
  c->add_option("--fps", o->fps, "video frames per simulated (and played) second (default 10)");
  o->ro.add_to(*c);
  c->callback([&action, c, o] {
    o->seed_given = c->count("--seed") > 0;
    action = [o] { return demo(*o); };
  });
}

}  // namespace fuselab::app
