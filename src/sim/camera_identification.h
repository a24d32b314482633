#pragma once
/// \file Camera identification mode (robot config `identification: {mode: camera}`, Player's
/// laservisualbarcode): a fiducial the laser finds gets an id only once the PTZ camera has turned and
/// zoomed onto it and read its colour bands (sensors/camera_id.h); identified beacons are remembered
/// by their position in the world. Simulation::step()'s identify phase (sim/simulation.h): identify()
/// after each laser scan, then update() every control tick.
#include <memory>
#include <vector>

#include "core/pose2.h"
#include "render/renderer.h"
#include "render/scene.h"
#include "robot/robot.h"
#include "robot/robot_model.h"
#include "sensors/camera_id.h"
#include "sensors/perception.h"
#include "sensors/ptz_camera.h"
#include "sim/robot_config.h"
#include "world/world_desc.h"

namespace fuselab {

class CameraIdentification {
 public:
  /// A beacon whose id the camera confirmed, at the position of the detection it was asked to look at.
  struct Beacon {
    Vec2 p_W;  ///< (unit: m)
    int id;
  };

  /// The PTZ head on `robot`'s config.mounts.ptz_pan_joint and ptz_tilt_joint (config.camera), a
  /// renderer of the calling thread, the identifier (config.identification) and what the camera sees:
  /// the world's scene (the robot's own links are behind the camera). Throws InputError(config.file,
  /// 0, …) when the robot has either joint missing.
  CameraIdentification(const WorldDesc& world, const RobotModel& robot, const RobotConfig& config);
  ~CameraIdentification();
  CameraIdentification(const CameraIdentification&) = delete;
  CameraIdentification& operator=(const CameraIdentification&) = delete;

  /// After a laser scan from `laser_W` with the robot at X_WR: each detection takes the id of the last
  /// remembered beacon within match_radius_m of its position in W (id_from_camera true), or −1
  /// (id_from_camera false). The first detection left at −1 is queued for a look when no look is
  /// pending or under way.
  void identify(std::vector<FiducialDetection>& fiducials, const Pose2& laser_W, const Pose2& X_WR);
  /// One control period (physics.control_period_s) of the look, `robot` where it is now: the PTZ
  /// turns, zooms and reads; a finished look ends the pending one and, when it confirmed an id,
  /// remembers that beacon; `robot`'s pan and tilt joints are then set to the PTZ's pan and tilt. The
  /// camera's frames see `world` as it is now: its dynamic bodies at their current poses.
  void update(Robot& robot, const World& world);

  const PtzCamera& ptz() const { return *ptz_; }
  const CameraIdentifier& identifier() const { return *identifier_; }
  /// The beacons identified so far, in the order their looks finished.
  const std::vector<Beacon>& beacons() const { return beacons_; }
  /// What the camera's frames draw: the world's visuals, dynamic bodies where the last update found them.
  const std::vector<SceneItem>& scene() const { return scene_; }
  /// True from a look's request to its result.
  bool pending() const { return pending_; }

 private:
  double dt_s_;
  double match_radius_m_;
  int pan_joint_ = -1, tilt_joint_ = -1;
  std::unique_ptr<PtzCamera> ptz_;
  std::unique_ptr<Renderer> renderer_;
  std::unique_ptr<CameraIdentifier> identifier_;
  std::vector<SceneItem> scene_;
  std::vector<Beacon> beacons_;
  Vec2 pending_p_W_;
  bool pending_ = false;
};

}  // namespace fuselab
