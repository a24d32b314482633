// The bench's small helpers in core: the monotonic stopwatch (never backwards, restarts, laps) and a
// Pose2 as an Eigen isometry (the same map as Pose2::transform_point, at the height asked for).
#include <gtest/gtest.h>

#include <thread>

#include "core/angles.h"
#include "core/pose2_isometry.h"
#include "core/stopwatch.h"

namespace fuselab {
namespace {

TEST(Stopwatch, NeverRunsBackwardsAndCountsAtLeastASleep) {
  const Stopwatch w;
  const double a = w.seconds();
  std::this_thread::sleep_for(std::chrono::milliseconds(3));
  const double b = w.seconds();
  EXPECT_GE(a, 0.0);
  EXPECT_GE(b, a);
  EXPECT_GE(b, 0.003);  // a steady clock: a sleep lasts at least its duration
}

TEST(Stopwatch, LapsSplitTheTimeAndRestartStartsAgain) {
  const Stopwatch total;
  Stopwatch w;
  std::this_thread::sleep_for(std::chrono::milliseconds(3));
  const double lap1 = w.lap();
  std::this_thread::sleep_for(std::chrono::milliseconds(3));
  const double lap2 = w.lap();
  EXPECT_GE(lap1, 0.003);
  EXPECT_GE(lap2, 0.003);  // the second lap counts from the first, each at least its sleep
  EXPECT_GE(total.seconds(), lap1 + lap2);  // consecutive laps do not overlap
  w.restart();
  const double after = w.seconds();
  EXPECT_LE(after, total.seconds() - lap1 - lap2);
  std::this_thread::sleep_for(std::chrono::milliseconds(3));
  EXPECT_GE(w.seconds(), after + 0.003);
}

TEST(PoseIsometry, MapsPointsAsThePoseDoesAtItsHeight) {
  const Pose2 p{1.5, -2.0, deg_to_rad(30)};
  const Eigen::Isometry3d X = isometry(p, 0.25);
  for (const Vec2 q : {Vec2{0, 0}, Vec2{1, 0}, Vec2{-0.5, 2}}) {
    const Vec2 expected = p.transform_point(q);
    const Eigen::Vector3d got = X * Eigen::Vector3d(q.x, q.y, 1.0);
    EXPECT_NEAR(got.x(), expected.x, 1e-12);
    EXPECT_NEAR(got.y(), expected.y, 1e-12);
    EXPECT_NEAR(got.z(), 1.25, 1e-12);  // z is lifted, not rotated
  }
  EXPECT_TRUE(isometry(Pose2{}).isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_EQ(isometry(p).translation().z(), 0.0);
  // yaw π/2: x of the pose's frame is y of the parent's
  EXPECT_TRUE((isometry(Pose2{0, 0, kPi / 2}).linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY()));
}

}  // namespace
}  // namespace fuselab
