// core/angles.h, vec2.h and pose2.h against values worked out by hand: angle wrapping at and around
// ±π, degree conversion, coarse_atan2 against std::atan2, vector algebra, and planar transforms and their composition.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/angles.h"
#include "core/pose2.h"
#include "core/vec2.h"

namespace fuselab {
namespace {

TEST(Angles, WrapIntoMinusPiPi) {
  EXPECT_EQ(wrap_angle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(wrap_angle(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(-kPi), kPi);  // the interval is (-π, π]
  EXPECT_NEAR(wrap_angle(7.0), 7.0 - 2 * kPi, 1e-15);
  EXPECT_NEAR(wrap_angle(-7.0), -7.0 + 2 * kPi, 1e-15);
  EXPECT_NEAR(wrap_angle(1.5 * kPi), -0.5 * kPi, 1e-15);
  EXPECT_NEAR(wrap_angle(-1.5 * kPi), 0.5 * kPi, 1e-15);
  EXPECT_NEAR(wrap_angle(100.0), 100.0 - 32 * kPi, 1e-13);  // 100 / 2π = 15.9: 16 turns off
  for (double a = -20.0; a < 20.0; a += 0.37) {
    const double w = wrap_angle(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    EXPECT_NEAR(std::cos(w), std::cos(a), 1e-12);
    EXPECT_NEAR(std::sin(w), std::sin(a), 1e-12);
  }
}

TEST(Angles, Degrees) {
  EXPECT_EQ(kPi, 3.141592653589793);
  EXPECT_DOUBLE_EQ(deg_to_rad(180.0), kPi);
  EXPECT_DOUBLE_EQ(deg_to_rad(-90.0), -kPi / 2);
  EXPECT_DOUBLE_EQ(rad_to_deg(kPi / 3), 60.0);
  EXPECT_DOUBLE_EQ(rad_to_deg(deg_to_rad(37.5)), 37.5);
}

// coarse_atan2's bound, 1e-7 rad, checked against std::atan2 around the whole circle (the octant
// boundaries and axes included) at radii from 1e-6 to 1e6; the polynomial alone is good to 2e-8.
TEST(Angles, CoarseAtan2IsWithinItsBoundEverywhere) {
  double worst = 0.0;
  for (double r : {1e-6, 0.37, 1.0, 8.0, 1e6})
    for (int k = 0; k <= 200000; ++k) {
      const double a = -kPi + 2.0 * kPi * k / 200000.0;
      const double x = r * std::cos(a), y = r * std::sin(a);
      worst = std::max(worst, std::abs(coarse_atan2(y, x) - std::atan2(y, x)));
    }
  for (double x : {-1.0, 0.0, 1.0})
    for (double y : {-1.0, 0.0, 1.0}) worst = std::max(worst, std::abs(coarse_atan2(y, x) - std::atan2(y, x)));
  EXPECT_LT(worst, 1e-7);
  EXPECT_GT(worst, 1e-10);  // it is an approximation: the check above is not comparing atan2 with itself
  EXPECT_EQ(coarse_atan2(0.0, 0.0), 0.0);
  EXPECT_NEAR(coarse_atan2(0.0, -1.0), kPi, 1e-7);
  EXPECT_NEAR(coarse_atan2(-1.0, 0.0), -kPi / 2, 1e-7);
}

TEST(Vec2, Algebra) {
  const Vec2 a{3, 4}, b{-1, 2};
  EXPECT_EQ(a + b, Vec2(2, 6));
  EXPECT_EQ(a - b, Vec2(4, 2));
  EXPECT_EQ(a * 2.0, Vec2(6, 8));
  EXPECT_EQ(2.0 * a, Vec2(6, 8));
  EXPECT_EQ(a / 2.0, Vec2(1.5, 2));
  EXPECT_EQ(-a, Vec2(-3, -4));
  EXPECT_EQ(a.norm(), 5.0);
  EXPECT_EQ(a.squared_norm(), 25.0);
  EXPECT_EQ(dot(a, b), 5.0);     // -3 + 8
  EXPECT_EQ(cross(a, b), 10.0);  // 3·2 − 4·(−1)
  EXPECT_EQ(cross(b, a), -10.0);
  EXPECT_DOUBLE_EQ(Vec2(0, 2).angle(), kPi / 2);
  EXPECT_DOUBLE_EQ(Vec2(-1, 0).angle(), kPi);
  const Vec2 p = Vec2::polar(kPi / 6, 2.0);
  EXPECT_NEAR(p.x, std::sqrt(3.0), 1e-15);
  EXPECT_NEAR(p.y, 1.0, 1e-15);
  Vec2 c = a;
  c += b;
  c -= Vec2(1, 1);
  c *= 3.0;
  EXPECT_EQ(c, Vec2(3, 15));
  EXPECT_NE(c, a);
}

TEST(Pose2, TransformsAndComposition) {
  const Pose2 X_AB{1.0, 2.0, kPi / 2};  // B at (1, 2), turned 90° left
  const Vec2 p_A = X_AB.transform_point({1.0, 0.0});  // B's x axis points along A's y
  EXPECT_NEAR(p_A.x, 1.0, 1e-15);
  EXPECT_NEAR(p_A.y, 3.0, 1e-15);
  const Vec2 d_A = X_AB.rotate({0.0, 2.0});  // B's y is A's −x; no translation for a direction
  EXPECT_NEAR(d_A.x, -2.0, 1e-15);
  EXPECT_NEAR(d_A.y, 0.0, 1e-15);
  const Vec2 back = X_AB.inverse_transform_point(p_A);
  EXPECT_NEAR(back.x, 1.0, 1e-15);
  EXPECT_NEAR(back.y, 0.0, 1e-15);
  EXPECT_EQ(X_AB.position(), Vec2(1.0, 2.0));
  // X_AC = X_AB · X_BC: C one metre ahead of B and turned a further 180°
  const Pose2 X_BC{1.0, 0.0, kPi};
  const Pose2 X_AC = X_AB * X_BC;
  EXPECT_NEAR(X_AC.x, 1.0, 1e-15);
  EXPECT_NEAR(X_AC.y, 3.0, 1e-15);
  EXPECT_NEAR(X_AC.yaw, -kPi / 2, 1e-15);  // 270° wrapped
  // composition agrees with transforming twice
  const Vec2 q{0.3, -0.7};
  const Vec2 twice = X_AB.transform_point(X_BC.transform_point(q)), once = X_AC.transform_point(q);
  EXPECT_NEAR(twice.x, once.x, 1e-14);
  EXPECT_NEAR(twice.y, once.y, 1e-14);
}

}  // namespace
}  // namespace fuselab
