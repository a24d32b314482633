// CameraIdentification on its own: a robot standing in scenario 2, 3 m west of the goal beacon (id 1,
// a 0.1 m cylinder at (6, 0)) and turned 30° away from it, is handed laser detections made by hand.
#include "sim/camera_identification.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/error.h"
#include "sim/robot_config.h"
#include "world/sdf_loader.h"
#include "world/world.h"

namespace fuselab {
namespace {

constexpr double kPi = 3.141592653589793;

RobotConfig camera_config() {
  RobotConfig c = load_robot_config(std::string(FUSELAB_SOURCE_DIR) + "/config/pioneer3dx.yaml");
  c.identification.camera = true;
  return c;
}

FiducialDetection detection(double bearing_rad, double range_m) {
  FiducialDetection d;
  d.bearing_rad = bearing_rad;
  d.range_m = range_m;
  d.id = 7;  // whatever the finder said: identify() decides
  return d;
}

struct Scene {
  WorldDesc desc = load_sdf_world(std::string(FUSELAB_SOURCE_DIR) + "/worlds/scenario2.sdf");
  RobotModel model = load_urdf(std::string(FUSELAB_SOURCE_DIR) + "/models/pioneer3dx/pioneer3dx.urdf");
  RobotConfig config = camera_config();
  Pose2 X_WR{3.0, 0.0, -kPi / 6};
  World world{desc, config.physics.world};
  std::unique_ptr<Robot> robot;
  Scene() {
    RobotBuildOptions build = config.build;
    build.X_W_root = Eigen::Isometry3d::Identity();
    build.X_W_root.linear() = Eigen::AngleAxisd(X_WR.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    build.X_W_root.translation() = Eigen::Vector3d(X_WR.x, X_WR.y, 0.0);
    robot = std::make_unique<Robot>(world, model, build);
  }
};

TEST(CameraIdentification, ARobotWithoutThePtzJointsIsAnInputError) {
  Scene s;
  RobotConfig c = s.config;
  c.file = "robot.yaml";
  c.mounts.ptz_tilt_joint = "no_such_joint";
  try {
    CameraIdentification camera(s.desc, s.model, c);
    ADD_FAILURE() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("camera mode needs the PTZ joints 'ptz_pan_joint' and 'no_such_joint'"),
              std::string::npos)
        << e.what();
  }
}

TEST(CameraIdentification, ReadsTheBeaconItWasShownThenNamesDetectionsNearIt) {
  Scene s;
  CameraIdentification camera(s.desc, s.model, s.config);
  const int pan = s.model.joint_index(s.config.mounts.ptz_pan_joint);
  const int tilt = s.model.joint_index(s.config.mounts.ptz_tilt_joint);
  ASSERT_GE(pan, 0);
  ASSERT_GE(tilt, 0);
  // the laser taken at R's origin: bearing +30° in R points along W's +x, so the goal beacon's near
  // surface (5.9, 0) is 2.9 m away; a second patch straight ahead of R, 1 m away, at (3.866, −0.5)
  std::vector<FiducialDetection> seen = {detection(kPi / 6, 2.9), detection(0.0, 1.0)};
  camera.identify(seen, s.X_WR, s.X_WR);
  EXPECT_EQ(seen[0].id, -1);
  EXPECT_FALSE(seen[0].id_from_camera);
  EXPECT_EQ(seen[1].id, -1);
  EXPECT_TRUE(camera.pending());
  EXPECT_TRUE(camera.identifier().busy());

  int ticks = 0;
  while (camera.beacons().empty() && ticks < 100) {
    camera.update(*s.robot, s.world);
    ++ticks;
    // the head's joints follow the PTZ every tick
    EXPECT_EQ(s.robot->joint_position(pan), camera.ptz().pan_rad());
    EXPECT_EQ(s.robot->joint_position(tilt), camera.ptz().tilt_rad());
  }
  ASSERT_EQ(camera.beacons().size(), 1u) << "no id after " << ticks << " ticks";
  EXPECT_GT(ticks, 1);  // the head had to turn first
  EXPECT_FALSE(camera.pending());
  EXPECT_FALSE(camera.identifier().busy());
  // one look, for the first unidentified detection, remembered where that detection was
  EXPECT_EQ(camera.identifier().looks_finished(), 1);
  EXPECT_EQ(camera.beacons()[0].id, 1);
  EXPECT_NEAR(camera.beacons()[0].p_W.x, 5.9, 1e-12);
  EXPECT_NEAR(camera.beacons()[0].p_W.y, 0.0, 1e-12);
  // the head turned towards the beacon, left of ahead (+30° from R's origin; the head sits ahead of it)
  EXPECT_GT(camera.ptz().pan_rad(), 0.3);
  EXPECT_LT(camera.ptz().pan_rad(), 0.75);

  // 0.25 m short of the beacon (inside match_radius_m = 0.3), 0.31 m short (outside), the 1 m patch
  std::vector<FiducialDetection> next = {detection(kPi / 6, 2.65), detection(kPi / 6, 2.59), detection(0.0, 1.0)};
  camera.identify(next, s.X_WR, s.X_WR);
  EXPECT_EQ(next[0].id, 1);
  EXPECT_TRUE(next[0].id_from_camera);
  EXPECT_EQ(next[1].id, -1);
  EXPECT_FALSE(next[1].id_from_camera);
  EXPECT_EQ(next[2].id, -1);
  EXPECT_TRUE(camera.pending());  // the camera was free again: the 0.31 m detection is queued
}

TEST(CameraIdentification, WithNothingToLookAtTheHeadStaysAhead) {
  Scene s;
  CameraIdentification camera(s.desc, s.model, s.config);
  std::vector<FiducialDetection> none;
  camera.identify(none, s.X_WR, s.X_WR);
  EXPECT_FALSE(camera.pending());
  for (int i = 0; i < 10; ++i) camera.update(*s.robot, s.world);
  EXPECT_EQ(camera.ptz().pan_rad(), 0.0);
  EXPECT_EQ(camera.identifier().frames_rendered(), 0);
  EXPECT_TRUE(camera.beacons().empty());
}

}  // namespace
}  // namespace fuselab
