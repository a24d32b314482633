#pragma once
/// \file The camera figures of `fuselab bench`: frames per second of one view, the run in
/// Simulation's camera identification mode beside the same run camera off, and the run with a frame
/// rendered and searched at the camera's rate all run long (docs/performance.md).
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "bench/bench_inputs.h"
#include "bench/demo_run.h"
#include "render/renderer.h"
#include "render/scene.h"

namespace fuselab::bench {

/// Frames per second rendering `scene` from X_WC at width × height: `frames` frames a repetition,
/// the median of `reps` (the meshes are uploaded before the timing).
double camera_fps(Renderer& renderer, const std::vector<SceneItem>& scene, const Eigen::Isometry3d& X_WC, double hfov_rad,
                  int width, int height, int frames, int reps);

struct CameraFigures {
  double fps_320x240 = 0.0, fps_640x480 = 0.0;  // the world from the camera link at the start pose
  RunSummary identify, identify_camera_off;      // from the camera start, camera on (identify) and off, interleaved
  RunSummary continuous;                         // from the start, a frame every camera period
  double run_camera_off_rtf = 0.0, run_camera_off_sim_s = 0.0;  // the camera-off run from the start (measure_rtf)
  double continuous_scene_ms = 0.0, continuous_render_ms = 0.0, continuous_decode_ms = 0.0;  // per frame, medians
  double fps_run_views_back_to_back = 0.0;       // the continuous run's own frames again, render only
  double peak_memory_mb = 0.0;                   // the process's peak after these runs
};

/// The section. `spec` is the camera-off run from --start, `off` its figures (measure_rtf);
/// `camera_start` the start of the identification runs.
CameraFigures measure_camera(const BenchInputs& in, const RunSpec& spec, const RtfFigures& off, const Pose2& camera_start,
                             Renderer& renderer, int reps);

/// camera_fps_320x240, camera_fps_640x480, rtf_camera, rtf_camera_run_camera_off,
/// camera_identify_ms_per_frame_in_run, run_setup_s_camera, camera_frames_per_run,
/// camera_frames_with_id, camera_looks_per_run, camera_beacons_identified_per_run,
/// camera_run_same_state_as_camera_off, phase_ms_per_sim_s_camera, rtf_camera_continuous,
/// camera_continuous_frames_per_run, camera_continuous_frames_with_id, camera_ms_per_frame_in_run,
/// camera_continuous_ms_per_frame {scene, render, decode}, phase_ms_per_sim_s_camera_continuous,
/// camera_fps_run_views_back_to_back, peak_memory_mb_camera_on.
nlohmann::json to_json(const CameraFigures& f);

}  // namespace fuselab::bench
