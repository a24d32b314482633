// The physics figure's two rigs: the plain-Bullet baseline and FuseLab's DriveRig drive the known
// distance of a ramped straight drive, agree with each other, stand still when not commanded, and the
// section's JSON has its keys. No timing is checked (the machine is noisy): only that it is a figure.
#include "bench/bullet_baseline.h"

#include <gtest/gtest.h>

#include <cmath>

#include "bench/physics.h"

namespace fuselab::bench {
namespace {

const DefaultRobot& robot() {
  static const DefaultRobot r = load_default_robot();
  return r;
}

// Straight at v from rest, ramped at the drive's acceleration limit a: after T seconds (T > v/a)
// it has covered v·T − v²/(2a).
double ramped_distance(double v, double a, double T) { return v * T - v * v / (2 * a); }

TEST(BulletBaseline, DrivesTheKnownDistanceOfARampedStraightDrive) {
  const RobotConfig& c = robot().config;
  const int steps = 500;
  const double T = steps * c.physics.dt_s;
  const DriveFigures f = bullet_baseline_drive(robot().model, c, DriveCommand{0.5, 0.0}, steps);
  const double expected = ramped_distance(0.5, c.drive.accel_mps2, T);
  EXPECT_GT(T, 0.5 / c.drive.accel_mps2);  // past the ramp
  EXPECT_NEAR(f.distance_m, expected, 0.02 * expected);
  EXPECT_TRUE(std::isfinite(f.steps_per_s));
  EXPECT_GT(f.steps_per_s, 0.0);
}

TEST(BulletBaseline, StandsStillWhenCommandedToStop) {
  const DriveFigures f = bullet_baseline_drive(robot().model, robot().config, DriveCommand{0.0, 0.0}, 200);
  EXPECT_LT(f.distance_m, 0.005);
}

TEST(BulletBaseline, DrivesAsFarAsFuseLabsOwnRigOnTheSameArc) {
  // the figure's sanity check: both rigs are the same robot with the same drive
  const DriveCommand arc{0.5, 0.3};
  const DriveFigures raw = bullet_baseline_drive(robot().model, robot().config, arc, 500);
  const DriveFigures fl = fuselab_drive(robot().model, robot().config, arc, 500);
  EXPECT_GT(fl.distance_m, 1.0);
  EXPECT_NEAR(raw.distance_m, fl.distance_m, 0.02 * fl.distance_m);
}

TEST(DriveRig, StepsItsWorldAndMeasuresTheDisplacement) {
  DriveRig rig(robot().model, robot().config, DriveCommand{0.5, 0.0});
  EXPECT_EQ(rig.dt_s(), robot().config.physics.dt_s);
  EXPECT_LT(rig.distance_m(), 1e-9);
  rig.step(500);
  const double expected = ramped_distance(0.5, robot().config.drive.accel_mps2, 500 * rig.dt_s());
  EXPECT_NEAR(rig.distance_m(), expected, 0.02 * expected);
}

TEST(MeasurePhysics, GivesFinitePositiveFiguresAndItsKeys) {
  const WorldDesc none;
  const PhysicsFigures f = measure_physics(BenchInputs{none, robot().model, robot().config, 1}, 200, 2);
  for (double v : {f.fuselab_steps_per_s, f.raw_steps_per_s, f.fuselab_distance_m, f.raw_distance_m}) {
    EXPECT_TRUE(std::isfinite(v));
    EXPECT_GT(v, 0.0);
  }
  const nlohmann::json j = to_json(f);
  for (const char* k : {"physics_steps_per_s", "bullet_raw_steps_per_s", "physics_ratio", "physics_drive_distance_m",
                        "bullet_raw_drive_distance_m"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j.size(), 5u);
  EXPECT_DOUBLE_EQ(j["physics_ratio"].get<double>(), f.fuselab_steps_per_s / f.raw_steps_per_s);
}

}  // namespace
}  // namespace fuselab::bench
