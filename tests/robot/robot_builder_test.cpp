// The URDF builder is general: another robot (revolute, prismatic, continuous and fixed joints; box,
// cylinder, sphere and mesh geometry; package:// and relative mesh paths) loads and moves as its joints say.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/error.h"
#include "robot/robot.h"
#include "world/world.h"
#include "support/expect_input_error.h"

namespace fuselab {
namespace {

const std::string kArm = std::string(FUSELAB_TEST_DATA_DIR) + "/robots/arm/arm.urdf";

TEST(UrdfModel, ReadsEveryJointTypeAndGeometryInFileOrder) {
  const RobotModel m = load_urdf(kArm);
  ASSERT_EQ(m.links.size(), 5u);
  EXPECT_EQ(m.links[0].name, "base");  // file order, not urdfdom's alphabetical one
  EXPECT_EQ(m.links[m.root].name, "base");
  ASSERT_EQ(m.joints.size(), 4u);
  EXPECT_EQ(m.joints[0].type, JointType::kRevolute);
  EXPECT_EQ(m.joints[1].type, JointType::kPrismatic);
  EXPECT_EQ(m.joints[2].type, JointType::kContinuous);
  EXPECT_EQ(m.joints[3].type, JointType::kFixed);
  EXPECT_DOUBLE_EQ(m.joints[0].lower, -1.5);
  EXPECT_DOUBLE_EQ(m.joints[1].upper, 0.2);
  // both mesh spellings resolve to the same file
  const auto& vis = m.links[1].visuals[0].geometry;
  const auto& col = m.links[1].collisions[0].geometry;
  ASSERT_EQ(vis.type, GeometryType::kMesh);
  ASSERT_EQ(col.type, GeometryType::kMesh);
  EXPECT_EQ(vis.mesh_path, col.mesh_path);
  EXPECT_EQ(col.mesh_scale, Eigen::Vector3d(0.5, 0.1, 0.1));
  // the tool frame: base → shoulder (0,0,0.3) → upper (0.5,0,0) → slider (0.1,0,0) → hand (0.05,0,0)
  const Eigen::Vector3d p = m.X_root_link(4).translation();
  EXPECT_NEAR(p.x(), 0.65, 1e-12);
  EXPECT_NEAR(p.z(), 0.3, 1e-12);
}

struct ArmRig {
  WorldDesc desc;
  World world{desc, [] {
                WorldConfig c;
                c.gravity_mps2 = 0.0;  // joint kinematics only
                return c;
              }()};
  RobotModel model = load_urdf(kArm);
  Robot robot{world, model, {}};
};

TEST(UrdfBuilder, OneBodyPerMovingPartAndFixedLinksMerged) {
  ArmRig rig;
  EXPECT_EQ(rig.robot.bodies().size(), 4u);  // base, upper, slider, hand (+ tool_frame merged into hand)
  EXPECT_NEAR(rig.robot.mass_kg(), 12.7, 1e-12);
  EXPECT_EQ(rig.robot.body_of_link(4), rig.robot.body_of_link(3));
  // every link where the URDF puts it at zero joint positions
  for (int l = 0; l < 5; ++l)
    EXPECT_LT((rig.robot.link_pose(l).translation() - rig.model.X_root_link(l).translation()).norm(), 1e-6) << l;
}

TEST(UrdfBuilder, RevoluteMotorTurnsTheChildTheWayTheAxisSays) {
  ArmRig rig;
  const int shoulder = rig.model.joint_index("shoulder");
  // base is free in zero gravity: hold it by making it very heavy relative to the arm is not needed;
  // the joint velocity is relative, and positive about +z must move the arm's tip towards +y
  for (int i = 0; i < 50; ++i) {
    rig.robot.set_joint_motor(shoulder, 1.0, 50.0, 0.01);
    rig.world.step(0.01);
  }
  EXPECT_NEAR(rig.robot.joint_velocity(shoulder), 1.0, 0.02);
  EXPECT_GT(rig.robot.joint_position(shoulder), 0.3);
  const Eigen::Vector3d tip_R = rig.robot.link_pose(0).inverse() * rig.robot.link_pose(3).translation();
  EXPECT_GT(tip_R.y(), 0.1);  // counter-clockwise about +z
}

TEST(UrdfBuilder, PrismaticMotorSlidesAlongItsAxisWithinItsLimits) {
  ArmRig rig;
  const int slide = rig.model.joint_index("slide");
  for (int i = 0; i < 200; ++i) {
    rig.robot.set_joint_motor(slide, 0.5, 100.0, 0.01);
    rig.world.step(0.01);
  }
  // 0.5 m/s for 2 s would be 1 m; the upper limit stops it at 0.2 m
  const Eigen::Vector3d slider_in_upper = rig.robot.link_pose(1).inverse() * rig.robot.link_pose(2).translation();
  EXPECT_NEAR(slider_in_upper.x(), 0.5 + 0.2, 0.01);
  EXPECT_NEAR(slider_in_upper.y(), 0.0, 1e-3);
}

TEST(UrdfBuilder, KinematicJointsArePosedDirectlyAndClampedToTheirLimits) {
  WorldDesc d;
  World w(d);
  const RobotModel m = load_urdf(kArm);
  RobotBuildOptions o;
  o.kinematic_joints = {"shoulder", "slide", "wrist"};
  Robot r(w, m, o);
  EXPECT_EQ(r.bodies().size(), 1u);  // everything rides on the base
  r.set_kinematic_position(m.joint_index("shoulder"), 3.0);  // beyond the 1.5 rad limit
  EXPECT_DOUBLE_EQ(r.joint_position(m.joint_index("shoulder")), 1.5);
  r.set_kinematic_position(m.joint_index("slide"), 0.1);
  const Eigen::Vector3d p = r.link_pose(0).inverse() * r.link_pose(2).translation();  // slider in base
  EXPECT_NEAR(p.x(), 0.6 * std::cos(1.5), 1e-6);
  EXPECT_NEAR(p.y(), 0.6 * std::sin(1.5), 1e-6);
  EXPECT_NEAR(p.z(), 0.3, 1e-6);
}

TEST(UrdfBuilder, AKinematicJointAboveASimulatedOneIsAnError) {
  WorldDesc d;
  World w(d);
  const RobotModel m = load_urdf(kArm);
  RobotBuildOptions o;
  o.kinematic_joints = {"shoulder"};  // slide and wrist below it are simulated
  EXPECT_INPUT_ERROR(Robot r(w, m, o), m.file, m.joints[1].line, "kinematic joint 'shoulder' has the simulated joint 'slide' below it");
}

TEST(UrdfBuilder, OnlyTheRollingWheelsGetTheWheelContactThreshold) {
  const RobotModel m = load_urdf(std::string(FUSELAB_SOURCE_DIR) + "/models/pioneer3dx/pioneer3dx.urdf");
  RobotBuildOptions o;
  o.kinematic_joints = {"ptz_pan_joint", "ptz_tilt_joint", "caster_swivel_joint", "caster_wheel_joint"};
  for (const double threshold : {0.0005, 0.002}) {
    WorldDesc d;
    World w(d);
    o.wheel_contact_threshold_m = threshold;
    Robot r(w, m, o);
    const btRigidBody* left = r.body_of_link(m.link_index("left_wheel"));
    const btRigidBody* right = r.body_of_link(m.link_index("right_wheel"));
    ASSERT_EQ(r.bodies().size(), 3u);  // chassis (with the caster and the PTZ head on it) and two wheels
    for (const btRigidBody* b : r.bodies()) {
      const double t = static_cast<double>(b->getContactProcessingThreshold());
      if (b == left || b == right) EXPECT_FLOAT_EQ(static_cast<float>(t), static_cast<float>(threshold));
      else EXPECT_GT(t, 1e10) << "the chassis keeps Bullet's default: every point";
    }
  }
}

}  // namespace
}  // namespace fuselab
