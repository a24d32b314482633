// Rng (core/rng.h) is xoshiro256** seeded through splitmix64: its first outputs against a separate
// implementation of the published algorithms (worked out in Python from their reference C code), the
// uniform draws' mapping, and the Gaussian draws' moments.
#include "core/rng.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>

namespace fuselab {
namespace {

TEST(Rng, XoshiroStarStarFromSplitmixSeeds) {
  Rng one(1);
  EXPECT_EQ(one.next_u64(), 0xb3f2af6d0fc710c5ull);
  EXPECT_EQ(one.next_u64(), 0x853b559647364ceaull);
  EXPECT_EQ(one.next_u64(), 0x92f89756082a4514ull);
  Rng zero(0);
  EXPECT_EQ(zero.next_u64(), 0x99ec5f36cb75f2b4ull);
  EXPECT_EQ(zero.next_u64(), 0xbf6e1f784956452aull);
}

TEST(Rng, UniformIsTheTop53BitsScaled) {
  Rng a(1), b(1);
  const std::uint64_t u = a.next_u64();
  EXPECT_EQ(b.uniform(), static_cast<double>(u >> 11) / 9007199254740992.0);
  EXPECT_DOUBLE_EQ(Rng(1).uniform(), 0.7029218331588505);
  Rng r(5);
  double lo = 1.0, hi = 0.0;
  for (int i = 0; i < 100000; ++i) {
    const double x = r.uniform(-2.0, 3.0);
    ASSERT_GE(x, -2.0);
    ASSERT_LT(x, 3.0);
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  EXPECT_LT(lo, -1.99);
  EXPECT_GT(hi, 2.99);
}

TEST(Rng, BelowStaysBelowAndCoversTheRange) {
  Rng r(9);
  std::set<std::uint64_t> seen;
  for (int i = 0; i < 10000; ++i) {
    const std::uint64_t k = r.below(7);
    ASSERT_LT(k, 7u);
    seen.insert(k);
  }
  EXPECT_EQ(seen.size(), 7u);
  EXPECT_EQ(r.below(0), 0u);
}

TEST(Rng, NormalHasMeanZeroAndUnitVariance) {
  Rng r(3);
  const int n = 200000;
  double sum = 0, sum2 = 0;
  int beyond2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal();
    sum += x;
    sum2 += x * x;
    if (std::abs(x) > 2.0) ++beyond2;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, 5.0 / std::sqrt(n));  // 5 standard errors
  EXPECT_NEAR(var, 1.0, 0.02);
  EXPECT_NEAR(beyond2 / static_cast<double>(n), 0.0455, 0.003);  // P(|Z| > 2) = 0.0455
  Rng s(3);
  EXPECT_NEAR(s.normal(10.0, 0.0), 10.0, 0.0);
}

TEST(Rng, SameSeedSameStreamReseedRestartsAndForksDiffer) {
  Rng a(42), b(42);
  for (int i = 0; i < 100; ++i) ASSERT_EQ(a.next_u64(), b.next_u64());
  const std::uint64_t first = Rng(42).next_u64();
  a.reseed(42);
  EXPECT_EQ(a.next_u64(), first);
  a.reseed(42);
  b.reseed(42);
  Rng f1 = a.fork(1), f2 = b.fork(2);
  EXPECT_NE(f1.next_u64(), f2.next_u64());
  a.reseed(42);
  b.reseed(42);
  EXPECT_EQ(a.fork(1).next_u64(), b.fork(1).next_u64());
}

}  // namespace
}  // namespace fuselab
