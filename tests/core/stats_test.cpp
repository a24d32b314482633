// The Wilson interval against values worked out by hand from its formula, and its edge cases.
#include "core/stats.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fuselab {
namespace {

TEST(Wilson, AllSuccessesGiveAnUpperBoundOfOne) {
  // k = n: centre = (1 + z²/2n)/(1 + z²/n), half = z/(1 + z²/n)·sqrt(z²/4n²), so lo = n/(n + z²)
  const double z = 1.959963984540054;
  for (int n : {3, 12, 27, 180}) {
    const auto [lo, hi] = wilson_interval(n, n);
    EXPECT_NEAR(lo, n / (n + z * z), 1e-12) << n;
    EXPECT_EQ(hi, 1.0);
  }
  // and none: hi = z²/(n + z²)
  const auto [lo0, hi0] = wilson_interval(0, 20);
  EXPECT_EQ(lo0, 0.0);
  EXPECT_NEAR(hi0, z * z / (20 + z * z), 1e-12);
}

TEST(Wilson, HalfOfFortyIsSymmetricAboutAHalf) {
  // p = 0.5, n = 40, z = 1.96: centre 0.5, half = 1.96/(1 + 3.8416/40)·sqrt(0.25/40 + 3.8416/6400)
  const auto [lo, hi] = wilson_interval(20, 40, 1.96);
  const double half = 1.96 / (1 + 3.8416 / 40) * std::sqrt(0.25 / 40 + 3.8416 / 6400);
  EXPECT_NEAR(lo, 0.5 - half, 1e-12);
  EXPECT_NEAR(hi, 0.5 + half, 1e-12);
  EXPECT_NEAR(half, 0.1480, 1e-4);  // the textbook 0.352–0.648 for 20 of 40
}

TEST(Wilson, NoTrialsSayNothing) {
  const auto [lo, hi] = wilson_interval(0, 0);
  EXPECT_EQ(lo, 0.0);
  EXPECT_EQ(hi, 1.0);
}

}  // namespace
}  // namespace fuselab
