// The camera figures on a one-second run: finite positive frame rates, the identification run in the
// camera-off run's state, frames at the camera's rate in the continuous run, and the section's keys.
#include "bench/camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

namespace fuselab::bench {
namespace {

TEST(MeasureCamera, AShortRunGivesFiguresAndLeavesTheStateAsCameraOff) {
  const DefaultRobot robot = load_default_robot();
  const WorldDesc world = load_data_world("scenario1.sdf");
  const BenchInputs in{world, robot.model, robot.config, 1};
  const RunSpec spec = run_spec(in, Pose2{0.5, -3.0, 0.0}, 1.0);
  const RtfFigures off = measure_rtf(spec, 1);
  Renderer renderer;
  const CameraFigures f = measure_camera(in, spec, off, Pose2{0.6, 0.0, 0.0}, renderer, 1);
  for (double v : {f.fps_320x240, f.fps_640x480, f.identify.rtf, f.identify_camera_off.rtf, f.continuous.rtf,
                   f.fps_run_views_back_to_back, f.peak_memory_mb}) {
    EXPECT_TRUE(std::isfinite(v));
    EXPECT_GT(v, 0.0);
  }
  // the camera does not move the robot
  EXPECT_EQ(f.identify.runs.front().hash, f.identify_camera_off.runs.front().hash);
  // 2 Hz for a second: a frame at the first tick, then one each 0.5 s (0.1, 0.5, 1.0 s)
  EXPECT_EQ(f.continuous.runs.front().frames, 3.0);
  EXPECT_EQ(f.continuous.runs.front().frame_views.size(), 3u);
  EXPECT_EQ(f.run_camera_off_rtf, off.summary.rtf);

  const nlohmann::json j = to_json(f);
  std::set<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.insert(k);
  EXPECT_EQ(keys, (std::set<std::string>{"camera_fps_320x240",
                                         "camera_fps_640x480",
                                         "rtf_camera",
                                         "rtf_camera_run_camera_off",
                                         "camera_identify_ms_per_frame_in_run",
                                         "run_setup_s_camera",
                                         "camera_frames_per_run",
                                         "camera_frames_with_id",
                                         "camera_looks_per_run",
                                         "camera_beacons_identified_per_run",
                                         "camera_run_same_state_as_camera_off",
                                         "phase_ms_per_sim_s_camera",
                                         "rtf_camera_continuous",
                                         "camera_continuous_frames_per_run",
                                         "camera_continuous_frames_with_id",
                                         "camera_ms_per_frame_in_run",
                                         "camera_continuous_ms_per_frame",
                                         "phase_ms_per_sim_s_camera_continuous",
                                         "camera_fps_run_views_back_to_back",
                                         "peak_memory_mb_camera_on"}));
  EXPECT_EQ(j["camera_run_same_state_as_camera_off"], true);
  EXPECT_EQ(j["camera_continuous_ms_per_frame"].size(), 3u);
}

TEST(CameraFps, RendersTheSceneAtAFiniteRate) {
  Renderer renderer;
  SceneItem box;
  box.geometry.box_size = {1.0, 1.0, 1.0};
  box.X_WG.translation() << 3, 0, 0.5;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.translation() << 0, 0, 0.5;
  const double fps = camera_fps(renderer, {box}, X_WC, 0.8, 160, 120, 5, 3);
  EXPECT_TRUE(std::isfinite(fps));
  EXPECT_GT(fps, 0.0);
}

}  // namespace
}  // namespace fuselab::bench
