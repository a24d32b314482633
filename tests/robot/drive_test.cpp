// Differential drive against the analytic kinematics: straight line, spin, arc, the acceleration
// ramp, a wall, determinism; and the MLCP matrix build (world/mlcp_solver.h) against Bullet's own at
// every step of drives with hinges, wall contacts and a pushed box (tests/world has the same check on
// hand-built bodies). Physics dt 1/30 s: the model's step (config/pioneer3dx.yaml,
// docs/robot.md).
#include <gtest/gtest.h>

#include <cmath>

#include "core/angles.h"
#include "robot/diff_drive.h"
#include "robot/robot.h"
#include "support/test_worlds.h"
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

  explicit Rig(WorldDesc d = {}, DiffDriveConfig cfg = {}) : desc(std::move(d)) {
    world = std::make_unique<World>(desc);
    const RobotModel model = load_urdf(std::string(FUSELAB_SOURCE_DIR) + "/models/pioneer3dx/pioneer3dx.urdf");
    RobotBuildOptions opt;
    // the robot config's defaults (config/pioneer3dx.yaml): PTZ and ideal caster kinematic, caster frictionless
    opt.kinematic_joints = {"ptz_pan_joint", "ptz_tilt_joint", "caster_swivel_joint", "caster_wheel_joint"};
    opt.link_friction = {{"caster_wheel", 0.0}};
    robot = std::make_unique<Robot>(*world, model, opt);
    drive = std::make_unique<DiffDrive>(*robot, cfg, 7);
    world->set_pre_tick([this](double dt) { drive->pre_tick(dt); });
  }
  void run(double seconds) {
    const int n = static_cast<int>(std::lround(seconds / kDt));
    for (int i = 0; i < n; ++i) world->step(kDt);
  }
  Eigen::Vector3d pos() const { return robot->root_pose().translation(); }
  double yaw() const {
    const Eigen::Matrix3d R = robot->root_pose().linear();
    return std::atan2(R(1, 0), R(0, 0));
  }
};

TEST(DiffDrive, ReadsWheelGeometryFromTheModel) {
  Rig rig;
  EXPECT_DOUBLE_EQ(rig.drive->wheel_radius_m(), 0.0975);
  EXPECT_NEAR(rig.drive->wheel_separation_m(), 0.33, 1e-12);
}

TEST(DiffDrive, StandsStillOnTheGround) {
  Rig rig;
  rig.run(2.0);
  EXPECT_NEAR(rig.pos().z(), 0.0, 0.005);  // base_link is on the ground
  EXPECT_NEAR(rig.pos().x(), 0.0, 0.002);
  EXPECT_NEAR(rig.pos().y(), 0.0, 0.002);
}

TEST(DiffDrive, StaysParkedForHalfAMinuteAndTheExactSolverNeverFallsBack) {
  // Without constraint force mixing the Dantzig solve failed every other step here once the wheels'
  // manifolds held two points each, and the sequential-impulse fallback let the robot creep 5.4 cm.
  Rig rig;
  rig.run(30.0);
  EXPECT_LT(std::hypot(rig.pos().x(), rig.pos().y()), 0.001);
  EXPECT_NEAR(rig.pos().z(), 0.0, 0.001);
  EXPECT_EQ(rig.world->solver_fallbacks(), 0);
}

TEST(DiffDrive, StraightAtHalfAMetrePerSecond) {
  Rig rig;
  rig.drive->set_command(0.5, 0.0);
  rig.run(3.0);  // 0.5 / 0.3 = 1.67 s to reach speed
  const Eigen::Vector3d p0 = rig.pos();
  const double yaw0 = rig.yaw();
  rig.run(5.0);
  const Eigen::Vector3d p1 = rig.pos();
  const double dist = p1.x() - p0.x();
  EXPECT_NEAR(dist, 2.5, 0.01 * 2.5);
  EXPECT_LT(std::abs(p1.y()), 0.01);
  EXPECT_LT(std::abs(rad_to_deg(rig.yaw() - yaw0)), 1.0);
  EXPECT_LT(std::abs(rad_to_deg(rig.yaw())), 1.0);
}

// A contact point stays on the wheel where it was found: k steps later, the wheel having rolled
// k·v·dt/r radians, it is r(1 − cos(k·v·dt/r)) above the ground. At 0.25 m/s and dt 1/30 s that is 0,
// 0.36, 1.42 and 3.19 mm for k = 0–3. Bullet keeps a point until it is farther than the manifold's
// breaking distance (2.8 mm here), so each wheel holds three; the wheel's contact threshold (0.5 mm,
// RobotBuildOptions) lets only the two lowest into the solve, and never the freshest out.
TEST(DiffDrive, ARollingWheelSolvesOnlyItsLowestContactPoints) {
  Rig rig;
  const double v = 0.25, r = rig.drive->wheel_radius_m();
  const double threshold = RobotBuildOptions{}.wheel_contact_threshold_m;
  ASSERT_DOUBLE_EQ(threshold, 0.0005);
  rig.drive->set_command(v, 0.0);
  rig.run(2.0);  // 0.83 s to reach 0.25 m/s at 0.3 m/s², then steady
  const btRigidBody* wheels[2] = {rig.robot->body_of_link(rig.robot->model().link_index("left_wheel")),
                                  rig.robot->body_of_link(rig.robot->model().link_index("right_wheel"))};
  for (int i = 0; i < 100; ++i) {
    rig.run(kDt);
    btDispatcher* d = rig.world->bullet().getDispatcher();
    for (const btRigidBody* wheel : wheels) {
      int points = 0, solved = 0;
      double lowest = 1.0, breaking = 0.0;
      for (int m = 0; m < d->getNumManifolds(); ++m) {
        const btPersistentManifold* pm = d->getManifoldByIndexInternal(m);
        if (pm->getBody0() != wheel && pm->getBody1() != wheel) continue;
        breaking = static_cast<double>(pm->getContactBreakingThreshold());
        for (int k = 0; k < pm->getNumContacts(); ++k) {
          const double dist = static_cast<double>(pm->getContactPoint(k).getDistance());
          ++points;
          if (dist <= static_cast<double>(pm->getContactProcessingThreshold())) ++solved;
          lowest = std::min(lowest, dist);
        }
      }
      // the analytic heights of the points k steps old, against the breaking distance and the threshold
      int expect_points = 0, expect_solved = 0;
      for (int k = 0; k < 10; ++k) {
        const double h = r * (1.0 - std::cos(k * v * kDt / r));
        if (h < breaking) ++expect_points;
        if (h <= threshold) ++expect_solved;
      }
      // Bullet's relative breaking distance: 0.02 × the half diagonal of the wheel's box, r × r × width
      ASSERT_NEAR(breaking, 0.02 * std::sqrt(2 * r * r + 0.0185 * 0.0185), 1e-6) << "at step " << i;
      EXPECT_EQ(points, expect_points) << "at step " << i;
      EXPECT_EQ(solved, expect_solved) << "at step " << i;
      EXPECT_LT(lowest, 1e-4) << "the wheel's freshest point is on the ground, at step " << i;
    }
  }
}

TEST(DiffDrive, RampFollowsTheAccelerationLimit) {
  Rig rig;
  rig.drive->set_command(0.5, 0.0);
  // after t s at 0.3 m/s² from rest: v = 0.3 t, x = 0.15 t²
  // The chassis rocks on its caster while it accelerates (its instantaneous velocity carries ±0.03 m/s
  // of pitching at any dt), so the speed at t = 1 s is the mean over 0.9–1.1 s: 0.3 m/s.
  rig.run(0.9);
  const double x09 = rig.pos().x();
  rig.run(0.1);
  EXPECT_NEAR(rig.pos().x(), 0.15, 0.02);
  rig.run(0.1);
  const double v1 = (rig.pos().x() - x09) / 0.2;
  EXPECT_NEAR(v1, 0.3, 0.015);
  rig.run(1.9);  // t = 3 s
  EXPECT_NEAR(rig.robot->root_linear_velocity().x(), 0.5, 0.01);
}

TEST(DiffDrive, SpinsInPlaceAtOneRadianPerSecond) {
  Rig rig;
  rig.drive->set_command(0.0, 1.0);
  rig.run(2.0);
  const double rate = rig.robot->root_angular_velocity().z();
  EXPECT_NEAR(rate, 1.0, 0.01);
  // mean rate over 3 s of unwrapped yaw
  double yaw_prev = rig.yaw(), total = 0.0;
  const int n = static_cast<int>(std::lround(3.0 / kDt));
  for (int i = 0; i < n; ++i) {
    rig.run(kDt);
    total += wrap_angle(rig.yaw() - yaw_prev);
    yaw_prev = rig.yaw();
  }
  EXPECT_NEAR(total / 3.0, 1.0, 0.01);
  EXPECT_LT(std::hypot(rig.pos().x(), rig.pos().y()), 0.05);
}

TEST(DiffDrive, ArcKeepsItsRadius) {
  Rig rig;
  rig.drive->set_command(0.3, 0.3);  // radius v/ω = 1 m
  rig.run(3.0);
  // fit the circle through positions sampled over the next 8 s: the radius is the distance from the centre
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i < 80; ++i) {
    rig.run(0.1);
    pts.emplace_back(rig.pos().x(), rig.pos().y());
  }
  // algebraic circle fit: x² + y² + D x + E y + F = 0
  Eigen::MatrixXd A(pts.size(), 3);
  Eigen::VectorXd b(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    A(i, 0) = pts[i].x();
    A(i, 1) = pts[i].y();
    A(i, 2) = 1;
    b(i) = -(pts[i].squaredNorm());
  }
  const Eigen::Vector3d s = A.colPivHouseholderQr().solve(b);
  const double r = std::sqrt(s(0) * s(0) / 4 + s(1) * s(1) / 4 - s(2));
  EXPECT_NEAR(r, 1.0, 0.01);
  EXPECT_EQ(rig.world->solver_fallbacks(), 0);
}

TEST(DiffDrive, StopsAtAWallWithoutTunnellingOrTipping) {
  WorldDesc d;
  ModelDesc wall;
  wall.name = "wall";
  wall.X_WM.translation() = Eigen::Vector3d(2.0, 0, 0.25);
  LinkDesc link;
  CollisionDesc c;
  c.geometry.type = GeometryType::kBox;
  c.geometry.box_size = {0.1, 4.0, 0.5};
  link.collisions.push_back(c);
  wall.links.push_back(link);
  d.models.push_back(wall);
  Rig rig(d, [] {
    DiffDriveConfig cfg;
    cfg.accel_mps2 = 3.0;  // reach full speed well before the wall
    return cfg;
  }());
  rig.drive->set_command(1.2, 0.0);
  double max_x = -1;
  for (int i = 0; i < 500; ++i) {
    rig.run(kDt);
    max_x = std::max(max_x, rig.pos().x());
  }
  // the front of the top plate (x = −0.03 + 0.2275 ahead of base_link) stops at the wall face x = 1.95;
  // a contact is found at the end of the step that made it, so the deepest transient penetration is
  // one step of travel at top speed (1.2 m/s × kDt)
  const double front = 0.2275 - 0.03;
  EXPECT_LT(max_x, 1.95 - front + 1.2 * kDt + 0.001);
  EXPECT_GT(rig.pos().x(), 1.95 - front - 0.05);
  const Eigen::Vector3d up = rig.robot->root_pose().linear().col(2);
  EXPECT_GT(up.z(), std::cos(deg_to_rad(5)));  // not tipped
  EXPECT_NEAR(rig.pos().z(), 0.0, 0.01);
}

TEST(DiffDrive, SameCommandTwiceGivesTheSameTrajectoryBits) {
  auto run = [] {
    Rig rig;
    std::vector<double> out;
    rig.drive->set_command(0.4, 0.2);
    for (int i = 0; i < 300; ++i) {
      rig.run(kDt);
      if (i == 150) rig.drive->set_command(-0.2, -0.5);
      out.push_back(rig.pos().x());
      out.push_back(rig.pos().y());
      out.push_back(rig.yaw());
    }
    return out;
  };
  const auto a = run(), b = run();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << i;
}

// A rig whose solver also runs Bullet's own matrix build at every step and compares (MlcpSolver's
// checked mode), reaching full speed within a few steps
struct CheckedRig : Rig {
  MlcpSolver* solver;
  explicit CheckedRig(WorldDesc d = {})
      : Rig(std::move(d), [] {
          DiffDriveConfig cfg;
          cfg.accel_mps2 = 3.0;
          return cfg;
        }()),
        solver(dynamic_cast<MlcpSolver*>(world->bullet().getConstraintSolver())) {
    if (solver) solver->set_checked(true);
  }
  void drive_for(double seconds, double v, double w) {
    drive->set_command(v, w);
    run(seconds);
  }
};

WorldDesc with(std::vector<ModelDesc> models) {
  WorldDesc d;
  d.models = std::move(models);
  return d;
}

TEST(MlcpSolver, DrivingAndTurningBuildsBulletsMatricesBitForBit) {
  CheckedRig rig;
  ASSERT_NE(rig.solver, nullptr);
  rig.drive_for(2.0, 0.6, 0.0);
  rig.drive_for(2.0, 0.3, 1.2);
  rig.drive_for(2.0, -0.4, -0.8);
  rig.drive_for(1.0, 0.0, 0.0);
  const MlcpSolver::Checks& c = rig.solver->checks();
  EXPECT_GE(c.builds, 200);  // one a step: 210 steps
  EXPECT_EQ(c.differing, 0);
  EXPECT_GT(c.max_two_body_rows, 0);  // the hinges
  EXPECT_EQ(rig.world->solver_fallbacks(), 0);
}

TEST(MlcpSolver, PressingAWallBuildsBulletsMatricesBitForBit) {
  CheckedRig rig(with({test::one_body("wall", test::pose(1.0, 0.0, 0.25), test::box_geometry(0.1, 4.0, 0.5))}));
  ASSERT_NE(rig.solver, nullptr);
  rig.drive_for(3.0, 1.2, 0.0);   // into the wall and on against it
  rig.drive_for(2.0, 0.8, 0.9);   // scraping along it
  rig.drive_for(1.0, -0.5, 0.0);  // and back off
  const MlcpSolver::Checks& c = rig.solver->checks();
  EXPECT_GE(c.builds, 170);
  EXPECT_EQ(c.differing, 0);
  CheckedRig open;
  open.drive_for(3.0, 1.2, 0.0);
  EXPECT_GT(c.max_rows, open.solver->checks().max_rows);  // the wall's contacts added rows
}

TEST(MlcpSolver, PushingALooseBoxBuildsBulletsMatricesBitForBit) {
  // a 1 kg box 0.4 m on a side ahead of the robot: its contacts with the chassis move two bodies
  CheckedRig rig(with({test::one_body("box", test::pose(0.8, 0.0, 0.2), test::box_geometry(0.4, 0.4, 0.4), false)}));
  ASSERT_NE(rig.solver, nullptr);
  rig.drive_for(4.0, 0.5, 0.0);
  rig.drive_for(2.0, 0.4, 0.5);
  const MlcpSolver::Checks& c = rig.solver->checks();
  EXPECT_GE(c.builds, 170);
  EXPECT_EQ(c.differing, 0);
  CheckedRig open;
  open.drive_for(4.0, 0.5, 0.0);
  EXPECT_GT(c.max_two_body_rows, open.solver->checks().max_two_body_rows);  // rows between robot and box
  const btRigidBody* box = nullptr;
  for (const WorldBody& b : rig.world->bodies())
    if (!b.is_static) box = b.rigid;
  ASSERT_NE(box, nullptr);
  EXPECT_GT(box->getWorldTransform().getOrigin().x(), 1.5);  // pushed on from 0.8 m
}

}  // namespace
}  // namespace fuselab
