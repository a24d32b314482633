// world/mlcp_solver.h's build against Bullet's own createMLCPFast, bit for bit, at every physics step
// of robot drives: the wheels' hinges and ground contacts, the chassis pressed against a wall, and a
// loose box pushed across the floor (contacts between two moving bodies). tests/world has the same
// check on hand-built bodies.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "support/test_worlds.h"
#include "robot/diff_drive.h"
#include "robot/robot.h"
#include "world/mlcp_solver.h"
#include "world/world.h"

namespace fuselab {
namespace {

constexpr double kDt = 1.0 / 30.0;  // PhysicsConfig's default dt_s

struct Rig {
  WorldDesc desc;
  std::unique_ptr<World> world;
  std::unique_ptr<Robot> robot;
  std::unique_ptr<DiffDrive> drive;
  MlcpSolver* solver = nullptr;

  explicit Rig(WorldDesc d) : desc(std::move(d)) {
    world = std::make_unique<World>(desc);
    const RobotModel model = load_urdf(std::string(FUSELAB_SOURCE_DIR) + "/models/pioneer3dx/pioneer3dx.urdf");
    RobotBuildOptions opt;  // as config/pioneer3dx.yaml builds it
    opt.kinematic_joints = {"ptz_pan_joint", "ptz_tilt_joint", "caster_swivel_joint", "caster_wheel_joint"};
    opt.link_friction = {{"caster_wheel", 0.0}};
    robot = std::make_unique<Robot>(*world, model, opt);
    DiffDriveConfig cfg;
    cfg.accel_mps2 = 3.0;
    drive = std::make_unique<DiffDrive>(*robot, cfg, 7);
    world->set_pre_tick([this](double dt) { drive->pre_tick(dt); });
    solver = dynamic_cast<MlcpSolver*>(world->bullet().getConstraintSolver());
    if (solver) solver->set_checked(true);
  }
  void run(double seconds, double v, double w) {
    drive->set_command(v, w);
    const int n = static_cast<int>(std::lround(seconds / kDt));
    for (int i = 0; i < n; ++i) world->step(kDt);
  }
};

WorldDesc with(std::vector<ModelDesc> models) {
  WorldDesc d;
  d.models = std::move(models);
  return d;
}

TEST(MlcpSolver, DrivingAndTurningBuildsBulletsMatricesBitForBit) {
  Rig rig(WorldDesc{});
  ASSERT_NE(rig.solver, nullptr);
  rig.run(2.0, 0.6, 0.0);
  rig.run(2.0, 0.3, 1.2);
  rig.run(2.0, -0.4, -0.8);
  rig.run(1.0, 0.0, 0.0);
  const MlcpSolver::Checks& c = rig.solver->checks();
  EXPECT_GE(c.builds, 200);  // one a step: 210 steps
  EXPECT_EQ(c.differing, 0);
  EXPECT_GT(c.max_two_body_rows, 0);  // the hinges
  EXPECT_EQ(rig.world->solver_fallbacks(), 0);
}

TEST(MlcpSolver, PressingAWallBuildsBulletsMatricesBitForBit) {
  Rig rig(with({test::one_body("wall", test::pose(1.0, 0.0, 0.25), test::box_geometry(0.1, 4.0, 0.5))}));
  ASSERT_NE(rig.solver, nullptr);
  rig.run(3.0, 1.2, 0.0);   // into the wall and on against it
  rig.run(2.0, 0.8, 0.9);   // scraping along it
  rig.run(1.0, -0.5, 0.0);  // and back off
  const MlcpSolver::Checks& c = rig.solver->checks();
  EXPECT_GE(c.builds, 170);
  EXPECT_EQ(c.differing, 0);
  Rig open(WorldDesc{});
  open.run(3.0, 1.2, 0.0);
  EXPECT_GT(c.max_rows, open.solver->checks().max_rows);  // the wall's contacts added rows
}

TEST(MlcpSolver, PushingALooseBoxBuildsBulletsMatricesBitForBit) {
  // a 1 kg box 0.4 m on a side ahead of the robot: its contacts with the chassis move two bodies
  Rig rig(with({test::one_body("box", test::pose(0.8, 0.0, 0.2), test::box_geometry(0.4, 0.4, 0.4), false)}));
  ASSERT_NE(rig.solver, nullptr);
  rig.run(4.0, 0.5, 0.0);
  rig.run(2.0, 0.4, 0.5);
  const MlcpSolver::Checks& c = rig.solver->checks();
  EXPECT_GE(c.builds, 170);
  EXPECT_EQ(c.differing, 0);
  Rig open(WorldDesc{});
  open.run(4.0, 0.5, 0.0);
  EXPECT_GT(c.max_two_body_rows, open.solver->checks().max_two_body_rows);  // rows between robot and box
  const btRigidBody* box = nullptr;
  for (const WorldBody& b : rig.world->bodies())
    if (!b.is_static) box = b.rigid;
  ASSERT_NE(box, nullptr);
  EXPECT_GT(box->getWorldTransform().getOrigin().x(), 1.5);  // pushed on from 0.8 m
}

}  // namespace
}  // namespace fuselab
