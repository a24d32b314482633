#include "behaviors/sonar_avoid.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/angles.h"
#include "core/yaml.h"

namespace fuselab {
namespace {

// The Pioneer 3-DX front ring headings (docs/robot.md), degrees.
const double kHeadingsDeg[8] = {90, 50, 30, 10, -10, -30, -50, -90};

Perception ring(const std::vector<double>& ranges) {
  Perception p;
  p.sonar.time_s = 0.0;
  for (std::size_t i = 0; i < ranges.size(); ++i) p.sonar.mount_R.push_back(Pose2{0.1, 0.0, deg_to_rad(kHeadingsDeg[i])});
  p.sonar.range_m = ranges;
  return p;
}

TEST(SonarAvoid, AllEchoesBeyondHorizonGiveZero) {
  SonarAvoidBehavior s;
  EXPECT_EQ(s.compute(ring(std::vector<double>(8, 5.0))), Vec2(0.0, 0.0));
  EXPECT_EQ(s.compute(Perception{}), Vec2(0.0, 0.0));
  EXPECT_EQ(s.name(), "sonar_avoid");
}

TEST(SonarAvoid, SameFormulaAsAvoidAtEachTransducersHeading) {
  SonarAvoidBehavior s;
  std::vector<double> r(8, 5.0);
  r[0] = 0.5;  // heading 90°: magnitude 3, pushes right
  r[4] = 1.0;  // heading -10°: magnitude 1, pushes to 170°
  r[7] = 2.0;  // exactly at the horizon: free
  const Vec2 v = s.compute(ring(r));
  EXPECT_NEAR(v.x, -std::cos(deg_to_rad(-10.0)), 1e-12);
  EXPECT_NEAR(v.y, -3.0 - std::sin(deg_to_rad(-10.0)), 1e-12);
}

TEST(SonarAvoid, NormalizeByTransducers) {
  SonarAvoidConfig cfg = SonarAvoidConfig::from_yaml(load_yaml_string("normalize: true\n", "s.yaml"), "s.yaml");
  SonarAvoidBehavior s(cfg);
  std::vector<double> r(8, 5.0);
  r[0] = 0.5;
  EXPECT_NEAR(s.compute(ring(r)).y, -3.0 / 8.0, 1e-15);
}

}  // namespace
}  // namespace fuselab
