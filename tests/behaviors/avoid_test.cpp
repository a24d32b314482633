// avoid: each field value below is worked out by hand from the paper's formula 2/d − 1 at
// bearing + 180°, on small synthetic scans whose ranges come from ray/wall geometry.
#include "behaviors/avoid.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/angles.h"
#include "core/error.h"
#include "core/yaml.h"
#include "support/expect_input_error.h"

namespace fuselab {
namespace {

Perception scan_of(const std::vector<double>& bearing_deg, const std::vector<double>& range_m) {
  Perception p;
  p.laser.time_s = 0.0;
  for (double b : bearing_deg) p.laser.bearing_rad.push_back(deg_to_rad(b));
  p.laser.range_m = range_m;
  p.laser.intensity.assign(range_m.size(), 0.0);
  p.laser.hit_model.assign(range_m.size(), -1);
  return p;
}

// The SICK LMS-200 layout: 181 readings, -90°..90° every 1°.
std::vector<double> lms_bearings_deg() {
  std::vector<double> b;
  for (int k = -90; k <= 90; ++k) b.push_back(k);
  return b;
}

TEST(Avoid, FreeSpaceGivesZero) {
  AvoidBehavior avoid;
  const Vec2 v = avoid.compute(scan_of(lms_bearings_deg(), std::vector<double>(181, 8.0)));
  EXPECT_EQ(v.x, 0.0);
  EXPECT_EQ(v.y, 0.0);
}

TEST(Avoid, NoScanGivesZero) {
  AvoidBehavior avoid;
  EXPECT_EQ(avoid.compute(Perception{}), Vec2(0.0, 0.0));
  EXPECT_EQ(avoid.name(), "avoid");
}

TEST(Avoid, SingleReadingAheadPushesBack) {
  AvoidBehavior avoid;
  // d = 1 m straight ahead: magnitude 2/1 - 1 = 1, direction 180°
  const Vec2 v = avoid.compute(scan_of({0.0}, {1.0}));
  EXPECT_NEAR(v.x, -1.0, 1e-15);
  EXPECT_NEAR(v.y, 0.0, 1e-15);
  // d = 0.5 m at 90° (left): magnitude 3, pushes to the right
  const Vec2 w = avoid.compute(scan_of({90.0}, {0.5}));
  EXPECT_NEAR(w.x, 0.0, 1e-15);
  EXPECT_NEAR(w.y, -3.0, 1e-15);
}

TEST(Avoid, WallOnTheLeft) {
  // wall along y = +1 m; rays at 90°, 60°, 30° meet it at 1, 1/sin 60° and 2 m (2 m: free)
  AvoidBehavior avoid;
  const double d60 = 1.0 / std::sin(deg_to_rad(60.0));
  const Vec2 v = avoid.compute(scan_of({90.0, 60.0, 30.0}, {1.0, d60, 2.0}));
  // 90°: magnitude 1 → (0, -1); 60°: magnitude 2 sin 60° - 1 = √3 - 1 at 240°
  const double m60 = std::sqrt(3.0) - 1.0;
  EXPECT_NEAR(v.x, -m60 / 2.0, 1e-12);
  EXPECT_NEAR(v.y, -(5.0 - std::sqrt(3.0)) / 2.0, 1e-12);
}

TEST(Avoid, CutOffAtTwoMetres) {
  AvoidBehavior avoid;
  EXPECT_EQ(avoid.compute(scan_of({0.0}, {2.0})), Vec2(0.0, 0.0));     // exactly 2 m: free
  EXPECT_EQ(avoid.compute(scan_of({0.0}, {2.0001})), Vec2(0.0, 0.0));  // beyond
  const Vec2 v = avoid.compute(scan_of({0.0}, {1.999}));               // just inside: 2/1.999 - 1
  EXPECT_NEAR(v.x, -(2.0 / 1.999 - 1.0), 1e-15);
  EXPECT_GT(-v.x, 5.0e-4);
}

TEST(Avoid, SymmetricCorridorPushesStraightBack) {
  // corridor 1 m wide (walls at y = ±0.5): ray at bearing b meets a wall at 0.5/|sin b|
  std::vector<double> bearings = lms_bearings_deg(), ranges;
  for (double b : bearings) {
    const double s = std::abs(std::sin(deg_to_rad(b)));
    ranges.push_back(s > 0.0 ? std::min(8.0, 0.5 / s) : 8.0);
  }
  AvoidBehavior avoid;
  const Vec2 v = avoid.compute(scan_of(bearings, ranges));
  // each reading inside 2 m (|sin b| > 1/4) gives magnitude 4|sin b| - 1 at b + 180°; the two walls
  // mirror each other, so y cancels, x = -Σ (4|sin b| - 1) cos b = -2 Σ_{b=15°..90°} (4 sin b - 1) cos b
  // (14° gives 0.5/sin 14° = 2.07 m: free; 15°: 1.93 m). Closed form of Σ sin b cos b = ½ Σ sin 2b and
  // Σ cos b over b = 15°..90° by the Dirichlet sums:
  const double x = deg_to_rad(1.0);
  const auto sum_cos = [](double a, double b, double step) {  // Σ_{k} cos(a + k step), a..b inclusive
    const double n = std::round((b - a) / step) + 1.0;
    return std::sin(n * step / 2.0) / std::sin(step / 2.0) * std::cos((a + b) / 2.0);
  };
  const auto sum_sin = [](double a, double b, double step) {
    const double n = std::round((b - a) / step) + 1.0;
    return std::sin(n * step / 2.0) / std::sin(step / 2.0) * std::sin((a + b) / 2.0);
  };
  const double a = deg_to_rad(15.0), b = deg_to_rad(90.0);
  const double expected_x = -2.0 * (2.0 * sum_sin(2 * a, 2 * b, 2 * x) - sum_cos(a, b, x));
  EXPECT_NEAR(v.x, expected_x, 1e-9);
  EXPECT_NEAR(v.y, 0.0, 1e-9);
  EXPECT_LT(v.x, -10.0);  // a narrow corridor pushes hard
}

TEST(Avoid, NormalizeDividesByReadings) {
  std::vector<double> ranges(181, 8.0);
  ranges[90] = 1.0;  // bearing 0
  AvoidConfig cfg;
  cfg.normalize = true;
  AvoidBehavior avoid(cfg);
  const Vec2 v = avoid.compute(scan_of(lms_bearings_deg(), ranges));
  EXPECT_NEAR(v.x, -1.0 / 181.0, 1e-15);
}

TEST(Avoid, ZeroRangeIsFiniteAndHorizonIsConfig) {
  AvoidBehavior avoid;
  EXPECT_NEAR(avoid.compute(scan_of({0.0}, {0.0})).x, -(2.0 / 0.01 - 1.0), 1e-12);
  AvoidConfig cfg;
  cfg.horizon_m = 3.0;
  AvoidBehavior wide(cfg);
  EXPECT_NEAR(wide.compute(scan_of({0.0}, {1.0})).x, -2.0, 1e-15);  // 3/1 - 1
  EXPECT_NEAR(wide.compute(scan_of({0.0}, {2.5})).x, -0.2, 1e-15);  // counts now
}

TEST(Avoid, YamlIsStrict) {
  const YAML::Node n = load_yaml_string("horizon_m: 3\ngain: 2\nnormalize: true\n", "x.yaml");
  const AvoidConfig c = AvoidConfig::from_yaml(n, "x.yaml");
  EXPECT_EQ(c.horizon_m, 3.0);
  EXPECT_EQ(c.gain, 2.0);
  EXPECT_TRUE(c.normalize);
  EXPECT_INPUT_ERROR(AvoidConfig::from_yaml(load_yaml_string("horizon_m: 3\nhorizn: 2\n", "x.yaml"), "x.yaml"), "x.yaml", 2,
                     "horizn");
  EXPECT_THROW(AvoidConfig::from_yaml(load_yaml_string("horizon_m: 0\n", "x.yaml"), "x.yaml"), InputError);
  EXPECT_THROW(AvoidConfig::from_yaml(load_yaml_string("min_range_m: 5\n", "x.yaml"), "x.yaml"), InputError);
}

}  // namespace
}  // namespace fuselab
