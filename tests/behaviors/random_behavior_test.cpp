#include "behaviors/random_behavior.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/angles.h"
#include "core/error.h"
#include "core/yaml.h"

namespace fuselab {
namespace {

Perception at(double t_s) {
  Perception p;
  p.time_s = t_s;
  return p;
}

TEST(Random, UnitVectorInTheFrontHalfByDefault) {
  RandomBehavior r;
  for (int i = 0; i < 2000; ++i) {
    const Vec2 v = r.compute(at(0.1 * i));
    EXPECT_NEAR(v.norm(), 1.0, 1e-15);
    EXPECT_LE(std::abs(v.angle()), 0.5 * kPi);
  }
  EXPECT_EQ(r.name(), "random");
}

TEST(Random, FullCircleReachesBehind) {
  RandomConfig cfg;
  cfg.full_circle = true;
  RandomBehavior r(cfg, 7);
  int behind = 0;
  for (int i = 0; i < 2000; ++i) behind += std::abs(r.direction_at(0.1 * i)) > 0.5 * kPi;
  EXPECT_GT(behind, 400);  // about half of ~100 directions, held ~20 samples each
}

TEST(Random, FunctionOfTimeAndSeedOnly) {
  RandomBehavior dense(RandomConfig{}, 42), sparse(RandomConfig{}, 42), other(RandomConfig{}, 43);
  std::vector<double> dense_at_whole_seconds;
  for (int i = 0; i <= 1000; ++i) {
    const double d = dense.direction_at(0.01 * i);
    if (i % 100 == 0) dense_at_whole_seconds.push_back(d);
  }
  int differs = 0;
  for (int s = 0; s <= 10; ++s) {
    EXPECT_EQ(sparse.direction_at(s), dense_at_whole_seconds[static_cast<std::size_t>(s)]);
    differs += other.direction_at(s) != dense_at_whole_seconds[static_cast<std::size_t>(s)];
  }
  EXPECT_GT(differs, 5);
  // back in time replays, reset restarts
  EXPECT_EQ(sparse.direction_at(3.0), dense_at_whole_seconds[3]);
  dense.reset(42);
  EXPECT_EQ(dense.direction_at(5.0), dense_at_whole_seconds[5]);
}

TEST(Random, PoissonRateMatchesTheMeanInterval) {
  RandomConfig cfg;
  cfg.mean_interval_s = 2.0;
  RandomBehavior r(cfg, 3);
  // 2000 s at 1 ms: ~1000 events expected (sd ≈ 32); double events inside 1 ms are ~0.5 expected
  int changes = 0;
  double last = r.direction_at(0.0);
  for (int i = 1; i <= 2000000; ++i) {
    const double d = r.direction_at(1e-3 * i);
    changes += d != last;
    last = d;
  }
  EXPECT_NEAR(changes, 1000, 130);
}

TEST(Random, Yaml) {
  const RandomConfig c = RandomConfig::from_yaml(
      load_yaml_string("mean_interval_s: 0.5\nfull_circle: true\nmagnitude: 3\n", "r.yaml"), "r.yaml");
  EXPECT_EQ(c.mean_interval_s, 0.5);
  EXPECT_TRUE(c.full_circle);
  RandomBehavior r(c);
  EXPECT_NEAR(r.compute(at(1.0)).norm(), 3.0, 1e-14);
  EXPECT_THROW(RandomConfig::from_yaml(load_yaml_string("mean_interval_s: 0\n", "r.yaml"), "r.yaml"), InputError);
}

}  // namespace
}  // namespace fuselab
