#include "sim/camera_identification.h"

#include "core/error.h"

namespace fuselab {

CameraIdentification::CameraIdentification(const WorldDesc& world, const RobotModel& robot, const RobotConfig& config)
    : dt_s_(config.physics.control_period_s), match_radius_m_(config.identification.match_radius_m) {
  pan_joint_ = robot.joint_index(config.mounts.ptz_pan_joint);
  tilt_joint_ = robot.joint_index(config.mounts.ptz_tilt_joint);
  if (pan_joint_ < 0 || tilt_joint_ < 0)
    throw InputError(config.file, 0, "identification: camera mode needs the PTZ joints '" + config.mounts.ptz_pan_joint +
                                         "' and '" + config.mounts.ptz_tilt_joint + "' in the robot");
  const RobotJoint& pj = robot.joints[static_cast<std::size_t>(pan_joint_)];
  const RobotJoint& tj = robot.joints[static_cast<std::size_t>(tilt_joint_)];
  PtzMount mount;
  mount.X_RP = robot.X_root_link(pj.parent) * pj.X_PJ;
  mount.X_PT = tj.X_PJ;
  ptz_ = std::make_unique<PtzCamera>(config.camera);
  renderer_ = std::make_unique<Renderer>();
  identifier_ = std::make_unique<CameraIdentifier>(*ptz_, *renderer_, mount, config.identification.camera_id);
  scene_ = scene_from_world(world);  // the camera sees the world; its own robot is behind it
}

CameraIdentification::~CameraIdentification() = default;

void CameraIdentification::identify(std::vector<FiducialDetection>& fiducials, const Pose2& laser_W, const Pose2& X_WR) {
  for (FiducialDetection& det : fiducials) {
    const Vec2 p_W = laser_W.transform_point(Vec2::polar(det.bearing_rad, det.range_m));
    int id = -1;
    for (const Beacon& b : beacons_)
      if ((b.p_W - p_W).norm() <= match_radius_m_) id = b.id;
    det.id = id;
    det.id_from_camera = id >= 0;
    if (id < 0 && !pending_ && !identifier_->busy()) {
      // the identifier wants the patch in R
      const Vec2 p_R = X_WR.inverse_transform_point(p_W);
      FiducialDetection req = det;
      req.bearing_rad = p_R.angle();
      req.range_m = p_R.norm();
      identifier_->request(req);
      pending_p_W_ = p_W;
      pending_ = true;
    }
  }
}

void CameraIdentification::update(Robot& robot, const World& world) {
  update_dynamic_bodies(scene_, world);
  identifier_->update(dt_s_, scene_, robot.root_pose());
  for (const CameraIdResult& r : identifier_->take_results()) {
    if (r.confident && r.detection.id >= 0) beacons_.push_back(Beacon{pending_p_W_, r.detection.id});
    pending_ = false;
  }
  robot.set_kinematic_position(pan_joint_, ptz_->pan_rad());
  robot.set_kinematic_position(tilt_joint_, ptz_->tilt_rad());
}

}  // namespace fuselab
