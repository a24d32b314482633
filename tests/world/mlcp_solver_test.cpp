// The MLCP build (world/mlcp_solver.h) against Bullet's own createMLCPFast, bit for bit, at every
// step of a pile of hand-built bodies: two boxes joined by a motored hinge tumbling on the floor, a
// loose box and a ball rolling into them. Joint rows, contacts with the fixed floor and contacts
// between two moving bodies. tests/robot/drive_test.cpp checks the robot's drives the same way.
#include <gtest/gtest.h>

#include <memory>

#include "support/test_worlds.h"
#include "world/mlcp_solver.h"
#include "world/world.h"

namespace fuselab {
namespace {

constexpr double kDt = 1.0 / 30.0;

btRigidBody* body_named(World& world, const WorldDesc& desc, const std::string& name) {
  for (const WorldBody& b : world.bodies())
    if (desc.models[static_cast<std::size_t>(b.model_index)].name == name) return b.rigid;
  return nullptr;
}

TEST(MlcpSolver, ATumblingHingedPairBuildsBulletsMatricesBitForBit) {
  WorldDesc d;
  d.models.push_back(test::one_body("a", test::pose(0.0, 0.0, 0.25), test::box_geometry(0.4, 0.4, 0.4), false));
  d.models.push_back(test::one_body("b", test::pose(0.45, 0.0, 0.25), test::box_geometry(0.4, 0.4, 0.4), false));
  d.models.push_back(test::one_body("loose", test::pose(0.2, 0.7, 0.25), test::box_geometry(0.3, 0.3, 0.3), false));
  d.models.push_back(test::one_body("ball", test::pose(0.2, -1.5, 0.15), test::sphere_geometry(0.15), false));
  World world(d);
  auto* solver = dynamic_cast<MlcpSolver*>(world.bullet().getConstraintSolver());
  ASSERT_NE(solver, nullptr);
  solver->set_checked(true);
  btRigidBody* a = body_named(world, d, "a");
  btRigidBody* b = body_named(world, d, "b");
  btRigidBody* ball = body_named(world, d, "ball");
  ASSERT_TRUE(a && b && ball);
  // the hinge on the boxes' shared edge, along y; its motor swings b up and over a
  auto hinge = std::make_unique<btHingeConstraint>(*a, *b, btVector3(0.225f, 0, -0.2f), btVector3(-0.225f, 0, -0.2f),
                                                   btVector3(0, 1, 0), btVector3(0, 1, 0));
  hinge->enableAngularMotor(true, 3.0f, 20.0f);
  world.bullet().addConstraint(hinge.get(), true);
  ball->setLinearVelocity(btVector3(0, 2.0f, 0));
  for (btRigidBody* r : {a, b, ball}) r->setActivationState(DISABLE_DEACTIVATION);
  for (int i = 0; i < 240; ++i) world.step(kDt);
  const MlcpSolver::Checks& c = solver->checks();
  EXPECT_GE(c.builds, 240);  // one an island a step: the loose box is often an island of its own
  EXPECT_EQ(c.differing, 0);
  // the hinge's five rows and its motor's, and at some step more: a contact between two moving bodies
  EXPECT_GT(c.max_two_body_rows, 6);
  EXPECT_GT(c.max_rows, c.max_two_body_rows);  // and the floor's contacts
  world.bullet().removeConstraint(hinge.get());
}

TEST(MlcpSolver, UncheckedItNeitherComparesNorCounts) {
  WorldDesc d;
  d.models.push_back(test::one_body("box", test::pose(0.0, 0.0, 0.3), test::box_geometry(0.4, 0.4, 0.4), false));
  World world(d);
  auto* solver = dynamic_cast<MlcpSolver*>(world.bullet().getConstraintSolver());
  ASSERT_NE(solver, nullptr);
  for (int i = 0; i < 30; ++i) world.step(kDt);
  EXPECT_EQ(solver->checks().builds, 0);
}

}  // namespace
}  // namespace fuselab
