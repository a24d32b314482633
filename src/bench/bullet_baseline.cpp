#include "bench/bullet_baseline.h"

#include <BulletDynamics/MLCPSolvers/btDantzigSolver.h>
#include <BulletDynamics/MLCPSolvers/btMLCPSolver.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "core/error.h"
#include "core/stopwatch.h"
#include "robot/diff_drive.h"
#include "robot/robot.h"

namespace fuselab::bench {
namespace {

struct RawRig {
  const DiffDriveConfig* drive = nullptr;
  DriveCommand command;
  double r_m = 0.0, b_m = 0.0, v_set = 0.0, w_set = 0.0;
  btHingeConstraint* left = nullptr;
  btHingeConstraint* right = nullptr;
};

void raw_tick(btDynamicsWorld* world, btScalar dt_f) {
  auto* rig = static_cast<RawRig*>(world->getWorldUserInfo());
  const double dt = dt_f;
  rig->v_set += std::clamp(rig->command.v_mps - rig->v_set, -rig->drive->accel_mps2 * dt, rig->drive->accel_mps2 * dt);
  rig->w_set += std::clamp(rig->command.omega_radps - rig->w_set, -rig->drive->rot_accel_radps2 * dt, rig->drive->rot_accel_radps2 * dt);
  const double l = (rig->v_set - rig->w_set * rig->b_m / 2) / rig->r_m, r = (rig->v_set + rig->w_set * rig->b_m / 2) / rig->r_m;
  const btScalar impulse = btScalar(rig->drive->max_wheel_torque_Nm * dt);
  rig->left->enableAngularMotor(true, btScalar(l), impulse);
  rig->right->enableAngularMotor(true, btScalar(r), impulse);
}

}  // namespace

DriveFigures bullet_baseline_drive(const RobotModel& model, const RobotConfig& config, const DriveCommand& command, int steps) {
  // the template: the robot as fuselab builds it (shapes, masses, frames are read from it)
  World tw(WorldDesc{}, config.physics.world);
  Robot robot(tw, model, config.build);
  DiffDrive probe(robot, config.drive, 1);
  const WorldConfig& wc = config.physics.world;

  btDefaultCollisionConfiguration cc;
  btCollisionDispatcher dispatcher(&cc);
  btDbvtBroadphase broadphase;
  std::unique_ptr<btMLCPSolverInterface> mlcp;
  std::unique_ptr<btConstraintSolver> solver;
  if (wc.solver == WorldConfig::Solver::kDantzig) {
    mlcp = std::make_unique<btDantzigSolver>();
    solver = std::make_unique<btMLCPSolver>(mlcp.get());
  } else {
    solver = std::make_unique<btSequentialImpulseConstraintSolver>();
  }
  btDiscreteDynamicsWorld world(&dispatcher, &broadphase, solver.get(), &cc);
  world.setGravity(btVector3(0, 0, btScalar(-wc.gravity_mps2)));
  world.getSolverInfo().m_numIterations = wc.solver_iterations;
  world.getSolverInfo().m_globalCfm = btScalar(wc.global_cfm);
  if (wc.solver == WorldConfig::Solver::kDantzig) world.getSolverInfo().m_minimumSolverBatchSize = 1;
  else if (wc.randomize_solver_order) world.getSolverInfo().m_solverMode |= SOLVER_RANDMIZE_ORDER;
  if (wc.two_friction_directions) world.getSolverInfo().m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;

  btStaticPlaneShape plane(btVector3(0, 0, 1), 0);
  SurfaceTable ground_table;
  ground_table.parts.push_back(SurfaceInfo{});
  btCollisionObject ground;
  ground.setCollisionShape(&plane);
  ground.setFriction(btScalar(wc.ground_friction));
  ground.setUserPointer(&ground_table);
  world.addCollisionObject(&ground, kGroupFloor, kGroupDynamic | kGroupRobot);

  std::vector<std::unique_ptr<btCompoundShape>> shapes;
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  std::vector<std::unique_ptr<btHingeConstraint>> hinges;
  for (btRigidBody* src : robot.bodies()) {
    const auto* c = static_cast<const btCompoundShape*>(src->getCollisionShape());
    auto compound = std::make_unique<btCompoundShape>(true);
    for (int k = 0; k < c->getNumChildShapes(); ++k)
      compound->addChildShape(c->getChildTransform(k), const_cast<btCollisionShape*>(c->getChildShape(k)));
    btRigidBody::btRigidBodyConstructionInfo info(btScalar(1.0) / src->getInvMass(), nullptr, compound.get(), src->getLocalInertia());
    info.m_startWorldTransform = src->getWorldTransform();
    info.m_friction = src->getFriction();
    auto rb = std::make_unique<btRigidBody>(info);
    rb->setContactProcessingThreshold(src->getContactProcessingThreshold());
    rb->setActivationState(DISABLE_DEACTIVATION);
    rb->setUserPointer(src->getUserPointer());
    rb->setCollisionFlags(rb->getCollisionFlags() | btCollisionObject::CF_CUSTOM_MATERIAL_CALLBACK);
    world.addRigidBody(rb.get(), kGroupRobot, kGroupStatic | kGroupDynamic | kGroupFloor);
    shapes.push_back(std::move(compound));
    bodies.push_back(std::move(rb));
  }
  auto copy_of = [&](const btRigidBody& b) -> btRigidBody& {
    for (std::size_t i = 0; i < robot.bodies().size(); ++i)
      if (robot.bodies()[i] == &b) return *bodies[i];
    throw RunError("bench: a hinge joins a body that is not the robot's");
  };
  RawRig rig;
  rig.drive = &config.drive;
  rig.command = command;
  rig.r_m = probe.wheel_radius_m();
  rig.b_m = probe.wheel_separation_m();
  const btRigidBody* left_wheel = robot.body_of_link(model.joints[static_cast<std::size_t>(model.joint_index(config.drive.left_wheel_joint))].child);
  const btRigidBody* right_wheel = robot.body_of_link(model.joints[static_cast<std::size_t>(model.joint_index(config.drive.right_wheel_joint))].child);
  for (int i = 0; i < tw.bullet().getNumConstraints(); ++i) {
    auto* h = dynamic_cast<btHingeConstraint*>(tw.bullet().getConstraint(i));
    if (!h) throw RunError("bench: the robot has a joint that is not a hinge; plain-Bullet rig covers hinges only");
    auto copy = std::make_unique<btHingeConstraint>(copy_of(h->getRigidBodyA()), copy_of(h->getRigidBodyB()), h->getAFrame(),
                                                    h->getBFrame(), false);
    if (h->hasLimit()) copy->setLimit(h->getLowerLimit(), h->getUpperLimit());
    world.addConstraint(copy.get(), true);
    if (&h->getRigidBodyA() == left_wheel) rig.left = copy.get();
    if (&h->getRigidBodyA() == right_wheel) rig.right = copy.get();
    hinges.push_back(std::move(copy));
  }
  if (!rig.left || !rig.right) throw RunError("bench: the plain-Bullet rig found no wheel hinges");
  world.setInternalTickCallback(&raw_tick, &rig, true);

  const btVector3 p0 = bodies.front()->getCenterOfMassPosition();
  const Stopwatch clock;
  for (int i = 0; i < steps; ++i) world.stepSimulation(btScalar(config.physics.dt_s), 0, btScalar(config.physics.dt_s));
  const double wall = clock.seconds();
  const btVector3 d = bodies.front()->getCenterOfMassPosition() - p0;
  DriveFigures f;
  f.distance_m = std::hypot(double(d.x()), double(d.y()));
  f.steps_per_s = steps / wall;

  for (auto& h : hinges) world.removeConstraint(h.get());
  for (auto& b : bodies) world.removeRigidBody(b.get());
  world.removeCollisionObject(&ground);
  return f;
}

}  // namespace fuselab::bench
