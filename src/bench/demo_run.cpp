#include "bench/demo_run.h"

#include "behaviors/behavior_factory.h"
#include "core/error.h"
#include "core/stats.h"
#include "core/stopwatch.h"
#include "learning/learner_config.h"
#include "render/band_decoder.h"
#include "sensors/laser.h"
#include "sim/scene_builder.h"

namespace fuselab::bench {

RunSpec run_spec(const BenchInputs& in, const Pose2& start, double duration_s) {
  RunSpec s;
  s.world = &in.world;
  s.robot = &in.robot;
  s.config = in.config;
  s.start = start;
  s.duration_s = duration_s;
  s.seed = in.seed;
  return s;
}

std::unique_ptr<Simulation> make_demo_simulation(const WorldDesc& world, const RobotModel& robot, const RobotConfig& config,
                                                 const Pose2& start, std::uint64_t seed) {
  auto sim = std::make_unique<Simulation>(world, robot, config, start, seed);
  sim->add_behavior(make_behavior("avoid", YAML::Node(), "bench"), 1.0);
  sim->add_behavior(make_behavior("wander", YAML::Node(), "bench"), 12.0);
  sim->command_controller();
  sim->enable_recording();
  sim->enable_learning(LearnerConfig{});
  return sim;
}

RunFigures demo_run(const RunSpec& s, Renderer* renderer) {
  RunFigures f;
  const Stopwatch setup;
  RobotConfig config = s.config;
  config.identification.camera = s.camera == RunSpec::Camera::kIdentify;
  const std::unique_ptr<Simulation> simulation = make_demo_simulation(*s.world, *s.robot, config, s.start, s.seed);
  Simulation& sim = *simulation;
  sim.set_duration(s.duration_s);
  sim.enable_phase_timer(true);
  const bool continuous = s.camera == RunSpec::Camera::kContinuous;
  std::unique_ptr<SimulationScene> scene;
  CameraView view;
  Image image;
  const int camera_link = s.robot->link_index(config.mounts.camera_link);
  if (continuous) {
    if (camera_link < 0) throw InputError(config.file, 0, "mounts.camera_link: the robot has no link '" + config.mounts.camera_link + "'");
    if (!renderer) throw RunError("bench: a continuous-camera run needs a renderer");
    scene = std::make_unique<SimulationScene>(*s.world);
  }
  const int laser_link = s.robot->link_index(config.mounts.laser_link);
  const double frame_period_s = 1.0 / config.camera.frame_rate_hz;
  double next_frame_s = 0.0;
  f.setup_s = setup.seconds();

  const Stopwatch loop;
  while (sim.end_reason() == EndReason::kRunning) {
    // the laser scans at the start of a tick: would it fall back to rayTest because the robot is tipped?
    f.laser_ticks += 1;
    f.laser_ticks_tilted += tilt_rad(sim.robot().link_pose(laser_link)) > config.sensors.laser.planar_tilt_tolerance_rad ? 1 : 0;
    sim.step();
    if (continuous && sim.time_s() + 1e-9 >= next_frame_s) {
      next_frame_s += frame_period_s;
      // a frame of the world + robot at its link poses from the camera's optical frame, wide open
      Stopwatch part;
      view = CameraView::perspective(camera_pose(sim), config.camera.wide_hfov_rad, config.camera.width, config.camera.height);
      const std::vector<SceneItem>& items = scene->update(sim);
      f.frame_scene_s += part.lap();
      renderer->render_into(items, view, image);
      f.frame_render_s += part.lap();
      const BandReading r = decode_fiducial_bands(image, config.camera.width / 2);
      f.frame_decode_s += part.lap();
      f.frames += 1;
      f.frame_views.emplace_back(view, items);
      f.ids_decoded += r.id >= 0 ? 1 : 0;
    }
  }
  f.wall_s = loop.seconds();
  // a benchmark run measures the loop over its whole duration: one that ended early is no figure
  if (!sim.end_message().empty()) throw RunError("bench: " + sim.end_message());
  f.sim_s = sim.time_s();
  f.phases = sim.phase_times();
  if (const CameraIdentifier* id = sim.camera_identifier()) {
    f.frames = id->frames_rendered();
    f.looks = id->looks_finished();
    f.ids_decoded = id->frames_read();
    f.beacons_identified = static_cast<double>(sim.identified_beacons());
  }
  for (const auto& t : sim.trajectory()) f.poses.push_back(t.X_WR);
  f.hash = sim.state_hash();
  f.solver_fallbacks = sim.world().solver_fallbacks();
  return f;
}

RunSummary summary_of(std::vector<RunFigures> runs) {
  if (runs.empty()) throw RunError("bench: a summary of no runs");
  RunSummary f;
  f.runs = std::move(runs);
  std::vector<double> rtf, setup;
  for (const RunFigures& r : f.runs) {
    rtf.push_back(r.sim_s / r.wall_s);
    setup.push_back(r.setup_s);
  }
  f.rtf = median(rtf);
  f.setup_s = median(setup);
  f.sim_s = f.runs.front().sim_s;
  return f;
}

RunSummary repeat_run(const RunSpec& spec, Renderer* renderer, int reps) {
  std::vector<RunFigures> runs;
  for (int r = 0; r < reps; ++r) runs.push_back(demo_run(spec, renderer));
  return summary_of(std::move(runs));
}

nlohmann::json phases_json(const std::vector<RunFigures>& runs) {
  nlohmann::json j = nlohmann::json::object();
  for (int p = 0; p < StepPhaseTimes::kCount; ++p) {
    std::vector<double> ms;
    for (const auto& r : runs) ms.push_back(1e3 * r.phases.seconds[p] / r.sim_s);
    j[StepPhaseTimes::name(p)] = median(ms);
  }
  return j;
}

RtfFigures measure_rtf(const RunSpec& spec, int reps) {
  RtfFigures f;
  f.summary = repeat_run(spec, nullptr, reps);
  f.repeats_identical = true;
  for (const auto& r : f.summary.runs) f.repeats_identical = f.repeats_identical && r.hash == f.summary.runs.front().hash;
  f.peak_memory_mb = peak_memory_mb();
  return f;
}

nlohmann::json to_json(const RtfFigures& f) {
  const RunFigures& first = f.summary.runs.front();
  return {{"rtf", f.summary.rtf},
          {"run_sim_s", f.summary.sim_s},
          {"run_setup_s", f.summary.setup_s},
          {"run_state_hash", first.hash},
          {"run_repeats_identical", f.repeats_identical},
          {"run_solver_fallbacks", first.solver_fallbacks},
          {"phase_ms_per_sim_s", phases_json(f.summary.runs)},
          {"peak_memory_mb_camera_off", f.peak_memory_mb}};
}

}  // namespace fuselab::bench
