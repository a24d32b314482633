// Simulation::skip_unread_sonar: the sonar ring is left out only while nothing reads it, and leaving
// it out changes nothing else: the same trajectory bits, the same laser scans, the same state hash.
#include <gtest/gtest.h>

#include <memory>

#include "behaviors/avoid.h"
#include "behaviors/sonar_avoid.h"
#include "behaviors/wander.h"
#include "core/files.h"
#include "robot/robot_model.h"
#include "sim/robot_config.h"
#include "sim/simulation.h"
#include "world/sdf_loader.h"

namespace fuselab {
namespace {

const std::string kSource = FUSELAB_SOURCE_DIR;

struct SonarRun {
  std::vector<double> xs;  // x, y, yaw of every trajectory sample
  std::vector<double> last_laser, last_sonar;
  std::uint64_t hash = 0;
};

SonarRun run(bool skip, bool sonar_behavior, bool perception_log) {
  static const WorldDesc world = load_sdf_world(kSource + "/worlds/scenario1.sdf");
  static const RobotConfig config = load_robot_config(default_robot_config_path());
  static const RobotModel robot = load_urdf(resolve_data_path(config.urdf).string());
  Simulation sim(world, robot, config, Pose2{0.5, -3.0, 0.0}, 7);  // the narrow corridor's mouth
  sim.add_behavior(std::make_unique<AvoidBehavior>(), 1.0);
  sim.add_behavior(std::make_unique<WanderBehavior>(), 12.0);
  if (sonar_behavior) sim.add_behavior(std::make_unique<SonarAvoidBehavior>(), 0.5);
  if (perception_log) sim.enable_perception_log();
  if (skip) sim.skip_unread_sonar();
  sim.command_controller();
  sim.set_duration(8.0);
  sim.run();
  SonarRun r;
  for (const TrajectorySample& s : sim.trajectory()) r.xs.insert(r.xs.end(), {s.X_WR.x, s.X_WR.y, s.X_WR.yaw});
  r.last_laser = sim.perception().laser.range_m;
  r.last_sonar = sim.perception().sonar.range_m;
  r.hash = sim.state_hash();
  return r;
}

TEST(UnreadSonar, LeftOutWhenNothingReadsItAndTheRunIsTheSameBits) {
  const SonarRun full = run(false, false, false), skipped = run(true, false, false);
  ASSERT_EQ(full.last_sonar.size(), 16u);  // the ring scanned
  EXPECT_TRUE(skipped.last_sonar.empty());
  EXPECT_GT(full.xs.size(), 3u * 60);
  EXPECT_EQ(full.xs, skipped.xs);
  EXPECT_EQ(full.last_laser, skipped.last_laser);
  EXPECT_EQ(full.hash, skipped.hash);
}

TEST(UnreadSonar, ScannedWhenABehaviorReadsIt) {
  const SonarRun full = run(false, true, false), asked = run(true, true, false);
  ASSERT_EQ(asked.last_sonar.size(), 16u);
  EXPECT_EQ(full.last_sonar, asked.last_sonar);
  EXPECT_EQ(full.xs, asked.xs);
}

TEST(UnreadSonar, ScannedWhenThePerceptionLogKeepsIt) {
  const SonarRun full = run(false, false, true), asked = run(true, false, true);
  ASSERT_EQ(asked.last_sonar.size(), 16u);
  EXPECT_EQ(full.last_sonar, asked.last_sonar);
  EXPECT_EQ(full.xs, asked.xs);
}

}  // namespace
}  // namespace fuselab
