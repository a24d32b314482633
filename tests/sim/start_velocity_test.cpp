// A robot started already driving: with the Pioneer's 0.3 m/s² ramp, a robot at rest covers
// ½·0.3·1² = 0.15 m in its first second at a 0.3 m/s command; one started at 0.3 m/s covers 0.3 m,
// and one started turning at 0.5 rad/s has turned 0.5 rad after a second.
#include <gtest/gtest.h>

#include <cmath>

#include "core/files.h"
#include "robot/robot_model.h"
#include "sim/robot_config.h"
#include "sim/simulation.h"
#include "world/sdf_loader.h"

namespace fuselab {
namespace {

const std::string kSource = FUSELAB_SOURCE_DIR;

struct Drive {
  double distance_m, yaw_rad, v_end;
};

Drive drive_one_second(double v, double omega, bool moving) {
  static const WorldDesc world = load_sdf_world(kSource + "/worlds/scenario1.sdf");
  static const RobotConfig config = load_robot_config(default_robot_config_path());
  static const RobotModel robot = load_urdf(resolve_data_path(config.urdf).string());
  Simulation sim(world, robot, config, Pose2{-3.0, 0.0, 0.0}, 1);  // the open start area
  sim.command_fixed(v, omega);
  if (moving) sim.set_start_velocity(v, omega);
  sim.set_duration(1.0);
  sim.run();
  const Pose2 p = sim.pose();
  return {std::hypot(p.x + 3.0, p.y), p.yaw, sim.trajectory().back().v_mps};
}

TEST(StartVelocity, ARobotStartedMovingKeepsItsSpeedFromTheFirstTick) {
  ASSERT_NEAR(load_robot_config(default_robot_config_path()).drive.accel_mps2, 0.3, 1e-12);
  const Drive rest = drive_one_second(0.3, 0.0, false), moving = drive_one_second(0.3, 0.0, true);
  EXPECT_NEAR(rest.distance_m, 0.15, 0.03);
  EXPECT_NEAR(moving.distance_m, 0.30, 0.015);
  EXPECT_NEAR(moving.v_end, 0.3, 0.01);
  EXPECT_NEAR(moving.yaw_rad, 0.0, 0.01);
}

TEST(StartVelocity, ARobotStartedTurningHasTurnedOmegaTimesT) {
  const Drive turning = drive_one_second(0.2, 0.5, true);
  EXPECT_NEAR(turning.yaw_rad, 0.5, 0.03);
  // an arc of radius v/ω = 0.4 m through 0.5 rad: chord 2·0.4·sin(0.25)
  EXPECT_NEAR(turning.distance_m, 2 * 0.4 * std::sin(0.25), 0.015);
}

}  // namespace
}  // namespace fuselab
