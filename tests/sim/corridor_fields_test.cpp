// The avoid and wander vectors Simulation computes for a robot centred in each corridor of
// worlds/scenario1.sdf, against the sums computed here from the laser's geometry alone: 181 readings
// over 180° (bearing θᵢ = −90° + i°), straight walls at ±W/2 from the laser's origin, which sits
// 0.018 m ahead of base_link (models/pioneer3dx/pioneer3dx.urdf), so a reading at θ hits a wall at
// d = (W/2)/|sin θ|; avoid adds (2/d − 1)·(cos(θ+π), sin(θ+π)) for d < 2 m and wander (cos θ, sin θ) for
// d ≥ 2 m (the paper's fields, docs/architecture.md). Noise and range quantisation are off (a copy of the robot
// config with sensors.laser.noise_sigma_m: 0 and range_resolution_m: 0), so the only error left is
// Bullet's float geometry. Then the continuous form of the same sums, w*(W) = 2(1/h − 1 + h/4)/h with
// h = W/2 (config/scenario1.yaml), against the ratio of the discrete ones.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "behaviors/behavior_factory.h"
#include "core/files.h"
#include "robot/robot_model.h"
#include "sim/robot_config.h"
#include "sim/simulation.h"
#include "world/sdf_loader.h"

namespace fuselab {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

/// A scratch folder removed at the end of the scope.
struct TempDir {
  fs::path path;
  TempDir() {
    std::string t = (fs::temp_directory_path() / "fuselab_fields_XXXXXX").string();
    path = ::mkdtemp(t.data());
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

/// The default robot config with the laser's noise and quantisation off, written to `dir`.
std::string noise_free_config(const fs::path& dir) {
  std::string text = read_file(default_robot_config_path());
  const std::string key = "\n  laser:\n";
  const auto at = text.find(key);
  if (at == std::string::npos || text.find(key, at + 1) != std::string::npos) {
    ADD_FAILURE() << "config/pioneer3dx.yaml: expected one sensors.laser section";
    return "";
  }
  text.insert(at + key.size(), "    noise_sigma_m: 0\n    range_resolution_m: 0\n");
  const fs::path p = dir / "pioneer3dx_noise_free.yaml";
  std::ofstream(p) << text;
  return p.string();
}

struct Expected {
  Vec2 avoid{0, 0}, wander{0, 0};
  std::vector<Vec2> borderline;  ///< unit vectors of readings at the 2 m horizon up to float rounding
};

/// The fields' sums for a laser centred between walls at ±half_width_m, 2 m horizon, 181 readings.
Expected analytic(double half_width_m) {
  Expected e;
  for (int i = 0; i <= 180; ++i) {
    const double th = -kPi / 2 + i * kPi / 180.0;
    const double s = std::abs(std::sin(th));
    const double d = s > 1e-12 ? half_width_m / s : 1e300;
    const Vec2 u{std::cos(th), std::sin(th)};
    if (std::abs(d - 2.0) < 1e-4) {
      // at the horizon itself: 0 to avoid (2/2 − 1), and a unit vector to wander when Bullet's float
      // range comes out ≥ 2 — either way is right, the test accepts both
      e.borderline.push_back(u);
    } else if (d < 2.0) {
      e.avoid.x -= (2.0 / d - 1.0) * u.x;
      e.avoid.y -= (2.0 / d - 1.0) * u.y;
    } else {
      e.wander.x += u.x;
      e.wander.y += u.y;
    }
  }
  return e;
}

struct Case {
  const char* name;
  double y_m;      ///< corridor centre line
  double width_m;  ///< clear width, wall face to wall face
};

class CorridorFields : public ::testing::TestWithParam<Case> {};

TEST_P(CorridorFields, SimulationVectorsEqualTheLaserGeometrySums) {
  const Case c = GetParam();
  TempDir tmp;
  const RobotConfig cfg = load_robot_config(noise_free_config(tmp.path));
  ASSERT_EQ(cfg.sensors.laser.noise_sigma_m, 0.0);
  ASSERT_EQ(cfg.sensors.laser.samples, 181);
  const RobotModel robot = load_urdf(resolve_data_path(cfg.urdf).string());
  const WorldDesc world = load_sdf_world(std::string(FUSELAB_SOURCE_DIR) + "/worlds/scenario1.sdf");
  // mid-corridor (the corridors run from x = 0 to 5 m): both ends are more than 2 m away
  Simulation sim(world, robot, cfg, Pose2{2.5, c.y_m, 0.0}, 1);
  sim.add_behavior(make_behavior("avoid", YAML::Node(), "test"), 1.0);
  sim.add_behavior(make_behavior("wander", YAML::Node(), "test"), 1.0);
  sim.sense_now();

  const LaserScan& scan = sim.perception().laser;
  ASSERT_EQ(scan.size(), 181u);
  for (std::size_t i = 0; i < scan.size(); ++i)
    ASSERT_NEAR(scan.bearing_rad[i], -kPi / 2 + static_cast<double>(i) * kPi / 180.0, 1e-12) << i;
  // the laser's origin: 0.018 m ahead of base_link, on the centre line
  EXPECT_NEAR(scan.origin_W.x, 2.5 + 0.018, 1e-5);
  EXPECT_NEAR(scan.origin_W.y, c.y_m, 1e-5);
  EXPECT_NEAR(scan.origin_W.yaw, 0.0, 1e-5);

  const Expected e = analytic(c.width_m / 2.0);
  const Vec2 avoid = sim.behavior_vectors().at(0);
  const Vec2 wander = sim.behavior_vectors().at(1);
  // Bullet's float geometry puts a wall ~1e-6 m off; Σ 2/d over ~160 readings moves by < 1e-3
  const double tol_avoid = 1e-3;
  EXPECT_NEAR(avoid.x, e.avoid.x, tol_avoid);
  EXPECT_NEAR(avoid.y, e.avoid.y, tol_avoid);
  // wander: the sum of the certain free readings plus some subset of the borderline ones
  bool matched = false;
  const std::size_t nb = e.borderline.size();
  ASSERT_LE(nb, 2u);
  for (unsigned mask = 0; mask < (1u << nb) && !matched; ++mask) {
    Vec2 w = e.wander;
    for (std::size_t k = 0; k < nb; ++k)
      if (mask & (1u << k)) w = Vec2{w.x + e.borderline[k].x, w.y + e.borderline[k].y};
    matched = std::abs(wander.x - w.x) < 1e-9 && std::abs(wander.y - w.y) < 1e-9;
  }
  EXPECT_TRUE(matched) << c.name << ": wander (" << wander.x << ", " << wander.y << "), certain part (" << e.wander.x
                       << ", " << e.wander.y << "), " << nb << " readings at the horizon";

  // the continuous form of the threshold: readings per radian 180/π, Σ → ∫; a 1° scan differs from it
  // by 4 % for the narrow corridor (10.67 vs 11.11), less for the others
  const double h = c.width_m / 2.0;
  const double w_star = 2.0 * (1.0 / h - 1.0 + h / 4.0) / h;
  const double ratio = -avoid.x / wander.x;
  EXPECT_NEAR(ratio, w_star, 0.05 * w_star) << c.name << ": discrete " << ratio << " continuous " << w_star;
}

INSTANTIATE_TEST_SUITE_P(Scenario1, CorridorFields,
                         ::testing::Values(Case{"narrow", -3.0, 0.7}, Case{"medium", 0.0, 1.2}, Case{"wide", 3.0, 2.0}),
                         [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace fuselab
