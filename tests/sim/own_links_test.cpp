// The laser and the sonar never see the robot's own links, whatever the PTZ head's pose.
#include <gtest/gtest.h>

#include <vector>

#include "core/angles.h"
#include "sim/simulation.h"

namespace fuselab {
namespace {

TEST(OwnLinks, NeverInAScanAtAnyPtzPose) {
  const std::string src = FUSELAB_SOURCE_DIR;
  WorldDesc empty;  // only the ground: every reading must be "no hit"
  const RobotModel m = load_urdf(src + "/models/pioneer3dx/pioneer3dx.urdf");
  const RobotConfig c = load_robot_config(src + "/config/pioneer3dx.yaml");
  Simulation sim(empty, m, c, Pose2{0, 0, 0.3}, 1);
  const int pan = m.joint_index(c.mounts.ptz_pan_joint), tilt = m.joint_index(c.mounts.ptz_tilt_joint);
  const int camera = m.link_index(c.mounts.camera_link);
  ASSERT_GE(camera, 0);
  std::vector<Eigen::Matrix3d> head_rotations;  // camera link orientation at each pose
  int clear_laser = 0, clear_sonar = 0;
  for (double p : {-98.0, -45.0, 0.0, 45.0, 98.0})
    for (double t : {-30.0, 0.0, 45.0, 88.0}) {
      sim.robot().set_kinematic_position(pan, deg_to_rad(p));
      sim.robot().set_kinematic_position(tilt, deg_to_rad(t));
      sim.sense_now();
      const Eigen::Matrix3d R = sim.robot().link_pose(camera).linear();
      bool new_pose = true;
      for (const Eigen::Matrix3d& seen : head_rotations) new_pose = new_pose && !(R - seen).isZero(1e-3);
      EXPECT_TRUE(new_pose) << "pan " << p << " tilt " << t << ": the head did not move";
      head_rotations.push_back(R);
      const LaserScan& s = sim.perception().laser;
      ASSERT_EQ(s.size(), 181u);
      for (std::size_t i = 0; i < s.size(); ++i) {
        ASSERT_EQ(s.range_m[i], s.max_range_m) << "pan " << p << " tilt " << t << " reading " << i;
        ASSERT_EQ(s.hit_model[i], -1);
        ++clear_laser;
      }
      for (double r : sim.perception().sonar.range_m) {
        ASSERT_EQ(r, sim.perception().sonar.max_range_m);
        ++clear_sonar;
      }
    }
  // 5 pan × 4 tilt poses, each a distinct head orientation; 181 laser readings and the
  // 16 transducers of config/pioneer3dx.yaml per pose, every one of them clear
  EXPECT_EQ(head_rotations.size(), 20u);
  EXPECT_EQ(clear_laser, 20 * 181);
  EXPECT_EQ(clear_sonar, 20 * 16);
}

}  // namespace
}  // namespace fuselab
