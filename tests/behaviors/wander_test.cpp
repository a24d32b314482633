// wander: unit vectors towards free readings (d ≥ 2 m) in the front 180°, checked against the
// closed form of Σ e^{ik·1°} (a Dirichlet sum) rather than against a re-summation.
#include "behaviors/wander.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/angles.h"
#include "core/error.h"
#include "core/yaml.h"

namespace fuselab {
namespace {

Perception scan_of(const std::vector<double>& bearing_deg, const std::vector<double>& range_m) {
  Perception p;
  p.laser.time_s = 0.0;
  for (double b : bearing_deg) p.laser.bearing_rad.push_back(deg_to_rad(b));
  p.laser.range_m = range_m;
  return p;
}

std::vector<double> bearings_deg(int from, int to) {
  std::vector<double> b;
  for (int k = from; k <= to; ++k) b.push_back(k);
  return b;
}

// Σ_{k=a}^{b} (cos k°, sin k°) = sin(n·0.5°)/sin(0.5°) · (cos m, sin m), n = b - a + 1, m = (a + b)/2.
Vec2 dirichlet(int a, int b) {
  const double n = b - a + 1;
  const double r = std::sin(n * deg_to_rad(0.5)) / std::sin(deg_to_rad(0.5));
  return Vec2::polar(deg_to_rad(0.5 * (a + b)), r);
}

TEST(Wander, FreeSpaceSumsEveryReading) {
  WanderBehavior wander;
  const Vec2 v = wander.compute(scan_of(bearings_deg(-90, 90), std::vector<double>(181, 8.0)));
  const Vec2 e = dirichlet(-90, 90);  // 114.59 straight ahead
  EXPECT_NEAR(v.x, e.x, 1e-9);
  EXPECT_NEAR(v.y, 0.0, 1e-9);
  EXPECT_NEAR(v.x, 114.5886, 1e-4);
  EXPECT_EQ(wander.name(), "wander");
}

TEST(Wander, WallOnTheLeftLeavesTheRightFree) {
  // wall along y = +1 m: a ray at b > 0 meets it at 1/sin b, inside 2 m for b > 30°
  std::vector<double> b = bearings_deg(-90, 90), r;
  for (double deg : b) {
    const double s = std::sin(deg_to_rad(deg));
    r.push_back(s > 0.0 ? std::min(8.0, 1.0 / s) : 8.0);
  }
  r[120] = 2.0;  // 30°: exactly 2 m (1/sin 30° may round either way), free by convention
  WanderBehavior wander;
  const Vec2 v = wander.compute(scan_of(b, r));
  const Vec2 e = dirichlet(-90, 30);  // 121 free readings centred on -30°
  EXPECT_NEAR(v.x, e.x, 1e-9);
  EXPECT_NEAR(v.y, e.y, 1e-9);
  EXPECT_NEAR(v.angle(), deg_to_rad(-30.0), 1e-12);
}

TEST(Wander, CorridorPointsAlongIt) {
  // corridor 1 m wide: only readings with 0.5/|sin b| ≥ 2, i.e. |b| ≤ 14°, are free
  std::vector<double> b = bearings_deg(-90, 90), r;
  for (double deg : b) {
    const double s = std::abs(std::sin(deg_to_rad(deg)));
    r.push_back(s > 0.0 ? std::min(8.0, 0.5 / s) : 8.0);
  }
  WanderBehavior wander;
  const Vec2 v = wander.compute(scan_of(b, r));
  EXPECT_NEAR(v.x, dirichlet(-14, 14).x, 1e-9);
  EXPECT_NEAR(v.y, 0.0, 1e-9);
}

TEST(Wander, ReadingsExactlyAtTwoMetresAreFree) {
  WanderBehavior wander;
  const Vec2 v = wander.compute(scan_of({0.0}, {2.0}));
  EXPECT_NEAR(v.x, 1.0, 1e-15);
  EXPECT_EQ(wander.compute(scan_of({0.0}, {1.9999})), Vec2(0.0, 0.0));
}

TEST(Wander, OnlyTheFrontHalfCounts) {
  WanderBehavior wander;
  // 100° and -135° are behind the 180° front field of view; 90° is its edge and counts
  const Vec2 v = wander.compute(scan_of({100.0, -135.0, 180.0, 90.0}, {8.0, 8.0, 8.0, 8.0}));
  EXPECT_NEAR(v.x, 0.0, 1e-15);
  EXPECT_NEAR(v.y, 1.0, 1e-15);
}

TEST(Wander, NormalizeDividesByReadingsInView) {
  WanderConfig cfg;
  cfg.normalize = true;
  WanderBehavior wander(cfg);
  const Vec2 v = wander.compute(scan_of(bearings_deg(-90, 90), std::vector<double>(181, 8.0)));
  EXPECT_NEAR(v.x, dirichlet(-90, 90).x / 181.0, 1e-12);
  // twice the resolution, same field: the normalised vectors agree to the discretisation
  std::vector<double> fine;
  for (int k = -180; k <= 180; ++k) fine.push_back(0.5 * k);
  const Vec2 w = wander.compute(scan_of(fine, std::vector<double>(361, 8.0)));
  EXPECT_NEAR(w.x, v.x, 0.01);
}

TEST(Wander, YamlDegrees) {
  const WanderConfig c =
      WanderConfig::from_yaml(load_yaml_string("half_fov_deg: 45\nmagnitude: 2\n", "w.yaml"), "w.yaml");
  EXPECT_NEAR(c.half_fov_rad, kPi / 4.0, 1e-15);
  WanderBehavior wander(c);
  const Vec2 v = wander.compute(scan_of({0.0, 60.0}, {8.0, 8.0}));
  EXPECT_NEAR(v.x, 2.0, 1e-15);
  EXPECT_NEAR(v.y, 0.0, 1e-15);
  EXPECT_THROW(WanderConfig::from_yaml(load_yaml_string("half_fov_deg: 200\n", "w.yaml"), "w.yaml"), InputError);
  EXPECT_THROW(WanderConfig::from_yaml(load_yaml_string("fov: 2\n", "w.yaml"), "w.yaml"), InputError);
}

}  // namespace
}  // namespace fuselab
