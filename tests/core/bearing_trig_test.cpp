// BearingTrig (src/core/bearing_trig.h): the same bits as std::cos and std::sin, for the list it was
// last given.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/angles.h"
#include "core/bearing_trig.h"

namespace fuselab {
namespace {

std::vector<double> laser_bearings(int n, double fov_rad) {
  std::vector<double> b(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) b[static_cast<std::size_t>(i)] = -fov_rad / 2 + fov_rad * i / (n - 1);
  return b;
}

TEST(BearingTrig, GivesTheBitsOfCosAndSinOfEachBearing) {
  const std::vector<double> b = laser_bearings(181, kPi);
  BearingTrig t;
  t.update(b);
  for (std::size_t i = 0; i < b.size(); ++i) {
    EXPECT_EQ(t.cos(i), std::cos(b[i])) << "bearing " << i;
    EXPECT_EQ(t.sin(i), std::sin(b[i])) << "bearing " << i;
  }
  EXPECT_EQ(t.cos(90), 1.0);  // straight ahead
  EXPECT_NEAR(t.sin(180), 1.0, 1e-15);  // 90° left
}

TEST(BearingTrig, FollowsANewListOfBearings) {
  BearingTrig t;
  t.update(laser_bearings(181, kPi));
  const std::vector<double> sonar = {deg_to_rad(90), deg_to_rad(50), deg_to_rad(30), deg_to_rad(-10)};
  t.update(sonar);
  for (std::size_t i = 0; i < sonar.size(); ++i) {
    EXPECT_EQ(t.cos(i), std::cos(sonar[i]));
    EXPECT_EQ(t.sin(i), std::sin(sonar[i]));
  }
  std::vector<double> moved = sonar;
  moved[2] = deg_to_rad(31);  // one bearing changes: its entry follows
  t.update(moved);
  EXPECT_EQ(t.cos(2), std::cos(deg_to_rad(31)));
  EXPECT_EQ(t.sin(3), std::sin(deg_to_rad(-10)));
}

}  // namespace
}  // namespace fuselab
