#pragma once
/// \file Camera-read fiducial ids (Player's laservisualbarcode): the laser finds a bright patch, the
/// PTZ turns and zooms onto it at its rated speeds over simulated time, and the three colour bands are
/// read from rendered images (render/band_decoder.h). An id is reported only when `confirm_frames`
/// consecutive frames read the same id and no frame of the look read another; a look that cannot
/// confirm ends with "no id".
///
/// A small state machine the step loop calls every tick:
///
///     idle ──request()──▶ slewing ──head on target──▶ reading ──confirmed / gave up──▶ idle (result)
#include <Eigen/Geometry>
#include <deque>
#include <string>
#include <vector>

#include "core/yaml.h"
#include "render/band_decoder.h"
#include "render/image.h"
#include "render/renderer.h"
#include "render/scene.h"
#include "sensors/perception.h"
#include "sensors/ptz_camera.h"

namespace fuselab {

/// What the camera expects of a beacon and how long it tries (Player's laservisualbarcode has the
/// same kind of parameters: the barcode's size is configured, not measured).
struct CameraIdConfig {
  double beacon_height_m = 0.45;    ///< height of the three bands together (unit: m)
  double beacon_center_z_m = 0.30;  ///< height of the bands' middle above the floor (unit: m)
  double fill_fraction = 0.6;       ///< fraction of the image height the bands should fill
  double aim_tolerance_rad = deg_to_rad(0.5);  ///< head counts as on target within this (unit: rad)
  int confirm_frames = 2;           ///< consecutive frames that must read the same id
  int max_frames = 6;               ///< frames read before giving up
  double timeout_s = 6.0;           ///< a look gives up after this much simulated time (unit: s)
  BandDecoderConfig decoder;        ///< pixel classification thresholds

  /// Throws InputError(file, 0, …) for non-positive sizes, a fill outside (0, 1], counts < 1.
  void validate(const std::string& file = "camera_id") const;
  /// Keys: beacon_height_m, beacon_center_z_m, fill_fraction, aim_tolerance_deg, confirm_frames,
  /// max_frames, timeout_s (unknown keys are errors).
  static CameraIdConfig from_yaml(YamlMap& map);
};

/// The outcome of one look.
struct CameraIdResult {
  /// The request, with `id` set and `id_from_camera` true when confident; id −1 otherwise.
  FiducialDetection detection;
  bool confident = false;   ///< true only when the id was confirmed
  double confidence = 0.0;  ///< mean column agreement of the confirming frames, 0 when not confident
  int frames = 0;           ///< frames rendered for this look
  double duration_s = 0.0;  ///< simulated time from the first update to the result (unit: s)
  std::string reason;       ///< why no id ("" when confident)
};

enum class CameraIdState { kIdle, kSlewing, kReading };

class CameraIdentifier {
 public:
  /// Uses (does not own) the PTZ state and a Renderer of the calling thread. While a look is under
  /// way, update() drives the PTZ: it sets its targets and calls ptz.update(dt) — the step loop must
  /// not move the PTZ as well.
  CameraIdentifier(PtzCamera& ptz, Renderer& renderer, const PtzMount& mount, const CameraIdConfig& config = {});

  /// Queues a bright patch to look at (bearing and range in R at the time of the request).
  void request(const FiducialDetection& detection);
  /// Advances the look by dt: turns and zooms the head, renders a frame at the PTZ frame rate once on
  /// target, decodes it. X_WR is the robot's pose now (the patch's world position is fixed at the
  /// first update after its request).
  void update(double dt_s, const std::vector<SceneItem>& scene, const Eigen::Isometry3d& X_WR);

  CameraIdState state() const { return state_; }
  bool busy() const { return state_ != CameraIdState::kIdle || !queue_.empty(); }
  /// Finished looks since the last call, oldest first.
  std::vector<CameraIdResult> take_results();
  /// The last frame rendered (empty before the first).
  const Image& last_frame() const { return frame_; }
  /// The reading of the last frame.
  const BandReading& last_reading() const { return reading_; }
  /// Frames rendered since construction, all looks together.
  int frames_rendered() const { return total_frames_; }
  /// Frames since construction whose bands read an id (confirmed or not).
  int frames_read() const { return frames_read_; }
  /// Looks finished since construction (confident or not).
  int looks_finished() const { return looks_; }
  /// Looks finished since construction that confirmed an id.
  int looks_confident() const { return looks_confident_; }

 private:
  void start_next(const Eigen::Isometry3d& X_WR);
  void aim(const Eigen::Isometry3d& X_WR, double& dist_m);
  void finish(bool confident, const std::string& reason);

  PtzCamera& ptz_;
  Renderer& renderer_;
  PtzMount mount_;
  CameraIdConfig config_;
  std::deque<FiducialDetection> queue_;
  std::vector<CameraIdResult> results_;
  CameraIdState state_ = CameraIdState::kIdle;
  FiducialDetection current_;
  Eigen::Vector3d p_W_target_ = Eigen::Vector3d::Zero();  ///< bands' middle in the world (unit: m)
  double radius_est_m_ = 0.0;
  double elapsed_s_ = 0.0;
  double since_frame_s_ = 0.0;
  int frames_ = 0;
  int total_frames_ = 0;
  int frames_read_ = 0;
  int looks_ = 0;
  int looks_confident_ = 0;
  int last_id_ = -1;
  int streak_ = 0;
  double agreement_sum_ = 0.0;
  bool disagreed_ = false;
  Image frame_;
  BandReading reading_;
};

}  // namespace fuselab
