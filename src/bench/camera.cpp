#include "bench/camera.h"

#include "core/pose2_isometry.h"
#include "core/stats.h"
#include "core/stopwatch.h"
#include "render/camera_view.h"
#include "robot/robot.h"

namespace fuselab::bench {

double camera_fps(Renderer& renderer, const std::vector<SceneItem>& scene, const Eigen::Isometry3d& X_WC, double hfov_rad,
                  int width, int height, int frames, int reps) {
  const CameraView v = CameraView::perspective(X_WC, hfov_rad, width, height);
  Image img;
  renderer.render_into(scene, v, img);  // uploads the meshes outside the timing
  std::vector<double> fps;
  for (int r = 0; r < reps; ++r) {
    const Stopwatch clock;
    for (int i = 0; i < frames; ++i) renderer.render_into(scene, v, img);
    fps.push_back(frames / clock.seconds());
  }
  return median(fps);
}

CameraFigures measure_camera(const BenchInputs& in, const RunSpec& spec, const RtfFigures& off, const Pose2& camera_start,
                             Renderer& renderer, int reps) {
  CameraFigures f;
  // frames per second of one view: the world from the camera link, the robot at the start pose
  const std::vector<SceneItem> scene = scene_from_world(in.world);
  const Eigen::Isometry3d X_WC = [&] {
    World w(WorldDesc{}, in.config.physics.world);
    RobotBuildOptions b = in.config.build;
    b.X_W_root = isometry(spec.start);
    Robot robot(w, in.robot, b);
    return robot.link_pose(in.config.mounts.camera_link);
  }();
  f.fps_320x240 = camera_fps(renderer, scene, X_WC, in.config.camera.wide_hfov_rad, 320, 240, 100, reps);
  f.fps_640x480 = camera_fps(renderer, scene, X_WC, in.config.camera.wide_hfov_rad, 640, 480, 50, reps);

  // Simulation's camera identification mode, the camera rendering at its rate only while it reads a
  // beacon the laser found (the way a run with `identification: {mode: camera}` goes) from
  // camera_start, where the laser sees the goal beacon; beside it the same run camera off, interleaved
  RunSpec cam = spec;
  cam.start = camera_start;
  RunSpec cam_off = cam;
  cam.camera = RunSpec::Camera::kIdentify;
  std::vector<RunFigures> runs_on, runs_off;  // interleaved, so both see the same machine
  for (int r = 0; r < reps; ++r) {
    runs_off.push_back(demo_run(cam_off, nullptr));
    runs_on.push_back(demo_run(cam, nullptr));
  }
  f.identify = summary_of(std::move(runs_on));
  f.identify_camera_off = summary_of(std::move(runs_off));

  // a frame every camera period all run long, rendered and searched by the bench
  RunSpec cont = spec;
  cont.camera = RunSpec::Camera::kContinuous;
  f.continuous = repeat_run(cont, &renderer, reps);
  f.run_camera_off_rtf = off.summary.rtf;
  f.run_camera_off_sim_s = off.summary.sim_s;
  {
    std::vector<double> sc, re, de;
    for (const auto& r : f.continuous.runs) {
      sc.push_back(1e3 * r.frame_scene_s / r.frames);
      re.push_back(1e3 * r.frame_render_s / r.frames);
      de.push_back(1e3 * r.frame_decode_s / r.frames);
    }
    f.continuous_scene_ms = median(sc);
    f.continuous_render_ms = median(re);
    f.continuous_decode_ms = median(de);
  }
  // the run's own frames again, back to back (render only): what the views cost without the run around
  // them, to compare with fps_320x240 (one view, down the corridor from the start pose)
  {
    const RunFigures& c0 = f.continuous.runs.front();
    std::vector<double> fps;
    Image img;
    for (int r = 0; r < reps; ++r) {
      const Stopwatch clock;
      for (const auto& [v, items] : c0.frame_views) renderer.render_into(items, v, img);
      fps.push_back(static_cast<double>(c0.frame_views.size()) / clock.seconds());
    }
    f.fps_run_views_back_to_back = median(fps);
  }
  f.peak_memory_mb = peak_memory_mb();
  return f;
}

nlohmann::json to_json(const CameraFigures& f) {
  const RunSummary& on = f.identify;
  const RunSummary& on_off = f.identify_camera_off;
  const RunFigures& c0 = f.continuous.runs.front();
  nlohmann::json j;
  j["camera_fps_320x240"] = f.fps_320x240;
  j["camera_fps_640x480"] = f.fps_640x480;
  j["rtf_camera"] = on.rtf;
  j["rtf_camera_run_camera_off"] = on_off.rtf;  // the same run (--camera-start) without the camera
  j["camera_identify_ms_per_frame_in_run"] =
      on.runs.front().frames > 0 ? 1e3 * (on.sim_s / on.rtf - on_off.sim_s / on_off.rtf) / on.runs.front().frames : 0.0;
  j["run_setup_s_camera"] = on.setup_s;  // includes the Simulation's own Renderer (OSMesa context, shaders)
  j["camera_frames_per_run"] = on.runs.front().frames;
  j["camera_frames_with_id"] = on.runs.front().ids_decoded;  // frames whose bands read an id
  j["camera_looks_per_run"] = on.runs.front().looks;
  j["camera_beacons_identified_per_run"] = on.runs.front().beacons_identified;
  // the camera does not move the robot: the same state at the end as the camera-off run
  j["camera_run_same_state_as_camera_off"] = on.runs.front().hash == on_off.runs.front().hash;
  j["phase_ms_per_sim_s_camera"] = phases_json(on.runs);
  j["rtf_camera_continuous"] = f.continuous.rtf;
  j["camera_continuous_frames_per_run"] = c0.frames;
  j["camera_continuous_frames_with_id"] = c0.ids_decoded;
  // what one frame adds to the run (scene of world + robot, render, readback, band search), from the medians
  j["camera_ms_per_frame_in_run"] =
      1e3 * (f.continuous.sim_s / f.continuous.rtf - f.run_camera_off_sim_s / f.run_camera_off_rtf) / c0.frames;
  j["camera_continuous_ms_per_frame"] = {
      {"scene", f.continuous_scene_ms}, {"render", f.continuous_render_ms}, {"decode", f.continuous_decode_ms}};
  j["phase_ms_per_sim_s_camera_continuous"] = phases_json(f.continuous.runs);
  j["camera_fps_run_views_back_to_back"] = f.fps_run_views_back_to_back;
  j["peak_memory_mb_camera_on"] = f.peak_memory_mb;
  return j;
}

}  // namespace fuselab::bench
