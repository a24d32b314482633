// SonarRing against an analytic wall: nearest echo over the cone, clamping, specular misses, noise.
#include "sensors/sonar.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/yaml.h"
#include "support/test_worlds.h"

namespace fuselab {
namespace {

using test::pose;

using test::wall_facing_at;

SonarConfig exact(int transducers = 1) {
  SonarConfig c;
  c.transducers = transducers;
  c.noise_sigma_m = 0.0;
  return c;
}

TEST(SonarRing, FacingAWallReadsItsDistance) {
  World w(wall_facing_at(2.0));
  SonarRing ring(w, exact(), 1);
  SonarScan s;
  ring.scan({pose(0, 0, 0.2)}, 1.0, s);
  ASSERT_EQ(s.range_m.size(), 1u);
  EXPECT_NEAR(s.range_m[0], 2.0, 1e-5);  // the axis ray is the nearest
  EXPECT_EQ(s.time_s, 1.0);
  EXPECT_EQ(s.max_range_m, 5.0);
}

TEST(SonarRing, TurnedTransducerReadsTheNearestRayOfItsCone) {
  // turned 40° from the wall's normal: rays at 25°…55° meet the wall at 2/cos(angle); the nearest is
  // the cone's edge at 25°, an incidence under the 60° critical angle
  World w(wall_facing_at(2.0));
  SonarRing ring(w, exact(), 1);
  SonarScan s;
  ring.scan({pose(0, 0, 0.2, deg_to_rad(40))}, 0.0, s);
  EXPECT_NEAR(s.range_m[0], 2.0 / std::cos(deg_to_rad(25)), 1e-5);
}

TEST(SonarRing, ObliqueWallBeyondTheCriticalAngleGivesNoEcho) {
  // turned 80°: the rays meet the wall at 65°…95°, all beyond 60°: no echo, max range
  World w(wall_facing_at(1.0));
  SonarRing ring(w, exact(), 1);
  SonarScan s;
  ring.scan({pose(0, 0, 0.2, deg_to_rad(80))}, 0.0, s);
  EXPECT_EQ(s.range_m[0], 5.0);
  // with a 70° critical angle the 65° edge ray echoes, at 1/cos 65°
  SonarConfig c = exact();
  c.critical_angle_rad = deg_to_rad(70);
  SonarRing lenient(w, c, 1);
  lenient.scan({pose(0, 0, 0.2, deg_to_rad(80))}, 0.0, s);
  EXPECT_NEAR(s.range_m[0], 1.0 / std::cos(deg_to_rad(65)), 1e-5);
}

TEST(SonarRing, ClampsToMinAndMaxAndReadsMaxWithoutEcho) {
  World near(wall_facing_at(0.05));
  SonarRing ring(near, exact(2), 1);
  SonarScan s;
  ring.scan({pose(0, 0, 0.2), pose(0, 0, 0.2, kPi)}, 0.0, s);
  EXPECT_EQ(s.range_m[0], 0.1);  // 5 cm, clamped to the 10 cm minimum
  EXPECT_EQ(s.range_m[1], 5.0);  // facing away: nothing
  World far(wall_facing_at(6.0));
  SonarRing ring2(far, exact(), 1);
  ring2.scan({pose(0, 0, 0.2)}, 0.0, s);
  EXPECT_EQ(s.range_m[0], 5.0);
}

TEST(SonarRing, NoiseIsSeededWithTheConfiguredSigma) {
  World w(wall_facing_at(2.0));
  SonarConfig c = exact(16);
  c.noise_sigma_m = 0.02;
  SonarRing a(w, c, 5), b(w, c, 5);
  std::vector<Eigen::Isometry3d> poses(16, pose(0, 0, 0.2));
  SonarScan sa, sb;
  double sum = 0, sum2 = 0;
  int n = 0;
  for (int k = 0; k < 400; ++k) {
    a.scan(poses, 0.1 * k, sa);
    b.scan(poses, 0.1 * k, sb);
    ASSERT_EQ(sa.range_m, sb.range_m);
    for (double r : sa.range_m) sum += r - 2.0, sum2 += (r - 2.0) * (r - 2.0), ++n;
  }
  const double mean = sum / n, sigma = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(sigma, 0.02, 0.02 * 0.05);  // n = 6400: σ's standard error is 0.9 %
  EXPECT_NEAR(mean, 0.0, 4 * 0.02 / std::sqrt(double(n)));
}

TEST(SonarRing, WrongNumberOfPosesAndBadConfigAreRejected) {
  World w(wall_facing_at(2.0));
  SonarRing ring(w, SonarConfig{}, 1);
  SonarScan s;
  EXPECT_THROW(ring.scan({pose(0, 0, 0.2)}, 0.0, s), InputError);
  SonarConfig c;
  c.max_range_m = 0.05;
  EXPECT_THROW(c.validate(), InputError);
  c = SonarConfig{};
  c.rays_per_cone = 0;
  EXPECT_THROW(SonarRing(w, c, 1), InputError);
  const auto n = load_yaml_string("cone_deg: 20\nrays_per_cone: 3\ncritical_angle_deg: 45\n", "s.yaml");
  const SonarConfig y = SonarConfig::from_yaml(n, "s.yaml");
  EXPECT_NEAR(y.cone_rad, deg_to_rad(20), 1e-15);
  EXPECT_EQ(y.rays_per_cone, 3);
  EXPECT_NEAR(y.critical_angle_rad, deg_to_rad(45), 1e-15);
  EXPECT_THROW(SonarConfig::from_yaml(load_yaml_string("cone: 20\n", "s.yaml"), "s.yaml"), InputError);
  // the whole sensors section
  const auto all = load_yaml_string("laser:\n  samples: 361\nsonar:\n  max_range_m: 4.335\n", "r.yaml");
  const SensorsConfig sc = SensorsConfig::from_yaml(all, "r.yaml");
  EXPECT_EQ(sc.laser.samples, 361);
  EXPECT_EQ(sc.sonar.max_range_m, 4.335);
  EXPECT_THROW(SensorsConfig::from_yaml(load_yaml_string("lidar: {}\n", "r.yaml"), "r.yaml"), InputError);
}

}  // namespace
}  // namespace fuselab
