// median(): the middle value of odd lists, the mean of the two middle ones of even lists, in any
// order, and 0 for none.
#include <gtest/gtest.h>

#include "core/stats.h"

namespace fuselab {
namespace {

TEST(Median, OfAnOddListIsItsMiddleValueInAnyOrder) {
  EXPECT_EQ(median({7.0}), 7.0);
  EXPECT_EQ(median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_EQ(median({5.0, -1.0, 100.0, 4.0, 4.5}), 4.5);
  EXPECT_EQ(median({2.0, 2.0, 9.0}), 2.0);
}

TEST(Median, OfAnEvenListIsTheMeanOfItsTwoMiddleValues) {
  EXPECT_EQ(median({1.0, 2.0}), 1.5);
  EXPECT_EQ(median({10.0, 1.0, 4.0, 2.0}), 3.0);
  EXPECT_EQ(median({-3.0, -1.0, 0.0, 8.0, 5.0, -2.0}), -0.5);
}

TEST(Median, OfNothingIsZero) { EXPECT_EQ(median({}), 0.0); }

}  // namespace
}  // namespace fuselab
