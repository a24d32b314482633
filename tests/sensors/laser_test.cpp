// Laser: ranges against analytic geometry computed here, reflectance, the robot's own group, moving
// bodies, seeded noise with the configured σ, config validation.
#include "sensors/laser.h"

#include <gtest/gtest.h>

#include <cmath>
#include <tuple>

#include "core/error.h"
#include "core/yaml.h"
#include "support/expect_input_error.h"
#include "support/test_worlds.h"

namespace fuselab {
namespace {

constexpr double kExact = 1e-5;  // 0.01 mm: the positions pass through Bullet's float transforms

using test::pose;

CollisionDesc box_collision(double sx, double sy, double sz, double retro = 0.0,
                            const Eigen::Isometry3d& X_LC = Eigen::Isometry3d::Identity()) {
  CollisionDesc c;
  c.geometry.type = GeometryType::kBox;
  c.geometry.box_size = Eigen::Vector3d(sx, sy, sz);
  c.laser_retro = retro;
  c.X_LC = X_LC;
  return c;
}

// A model with one link; z of the model frame is at half the height so it stands on the ground.
ModelDesc model(const std::string& name, const Eigen::Isometry3d& X_WM, std::vector<CollisionDesc> cs,
                bool is_static = true, double mass_kg = 0.0) {
  ModelDesc m;
  m.name = name;
  m.is_static = is_static;
  m.X_WM = X_WM;
  LinkDesc l;
  l.name = "link";
  l.mass_kg = mass_kg;
  l.collisions = std::move(cs);
  m.links.push_back(l);
  return m;
}

ModelDesc box(const std::string& name, double x, double y, double yaw, double sx, double sy, double retro = 0.0) {
  return model(name, pose(x, y, 0.5, yaw), {box_collision(sx, sy, 1.0, retro)});
}

ModelDesc cylinder(const std::string& name, double x, double y, double r) {
  CollisionDesc c;
  c.geometry.type = GeometryType::kCylinder;
  c.geometry.radius = r;
  c.geometry.length = 1.0;
  return model(name, pose(x, y, 0.5, 0.0), {c});
}

// Entry distance of the ray from (ox, oy) at world angle a into the box centred at (cx, cy), turned by
// yaw, of size sx × sy (slab method in the box frame). Returns +inf for a miss and NaN when the ray
// passes within 1 mm of a corner (grazing: either answer is right).
double ray_box(double ox, double oy, double a, double cx, double cy, double yaw, double sx, double sy) {
  const double c = std::cos(-yaw), sn = std::sin(-yaw);
  const double lx = c * (ox - cx) - sn * (oy - cy), ly = sn * (ox - cx) + c * (oy - cy);
  const double dx = c * std::cos(a) - sn * std::sin(a), dy = sn * std::cos(a) + c * std::sin(a);
  double t0 = 0, t1 = 1e9;
  for (auto [o, d, h] : {std::tuple{lx, dx, sx / 2}, std::tuple{ly, dy, sy / 2}}) {
    if (std::abs(d) < 1e-15) {
      if (std::abs(o) > h) return INFINITY;
      continue;
    }
    double ta = (-h - o) / d, tb = (h - o) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta), t1 = std::min(t1, tb);
  }
  if (t0 > t1) return t0 - t1 < 1e-3 ? NAN : INFINITY;
  return t1 - t0 < 1e-3 ? NAN : t0;
}

LaserConfig exact_config(int samples = 181) {
  LaserConfig c;
  c.samples = samples;
  c.noise_sigma_m = 0.0;
  c.range_resolution_m = 0.0;
  return c;
}

const Eigen::Isometry3d kLaserPose = pose(0.0, 0.0, 0.3, 0.0);

TEST(Laser, BearingsRunCounterClockwiseOverTheFieldOfView) {
  WorldDesc d;
  World w(d);
  Laser laser(w, exact_config(361), 1);
  LaserScan s;
  laser.scan(kLaserPose, 0.5, s);
  ASSERT_EQ(s.size(), 361u);
  EXPECT_DOUBLE_EQ(s.bearing_rad.front(), -kPi / 2);
  EXPECT_DOUBLE_EQ(s.bearing_rad.back(), kPi / 2);
  EXPECT_NEAR(s.bearing_rad[180], 0.0, 1e-15);
  EXPECT_NEAR(s.bearing_rad[1] - s.bearing_rad[0], deg_to_rad(0.5), 1e-15);
  EXPECT_EQ(s.time_s, 0.5);
  // an empty world: every ray misses and reads the maximum, no intensity, no model
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_EQ(s.range_m[i], 8.0);
    EXPECT_EQ(s.intensity[i], 0.0);
    EXPECT_EQ(s.hit_model[i], -1);
  }
}

TEST(Laser, WallAheadReadsDistanceOverCosine) {
  const double d = 2.0, t = 0.2, half_len = 5.0;
  WorldDesc desc;
  desc.models.push_back(box("wall", d + t / 2, 0.0, 0.0, t, 2 * half_len));
  World w(desc);
  Laser laser(w, exact_config(), 1);
  LaserScan s;
  laser.scan(kLaserPose, 0.0, s);
  int hits = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double b = s.bearing_rad[i];
    const double c = std::cos(b);
    const bool on_wall = c > 1e-9 && std::abs(d * std::tan(b)) < half_len && d / c < 8.0;
    if (on_wall) {
      EXPECT_NEAR(s.range_m[i], d / c, kExact) << "bearing " << b;
      EXPECT_EQ(s.hit_model[i], 0);
      ++hits;
    } else {
      EXPECT_EQ(s.range_m[i], 8.0) << "bearing " << b;
      EXPECT_EQ(s.hit_model[i], -1);
    }
  }
  // |bearing| < atan(5/2) = 68.2°: 137 readings
  EXPECT_EQ(hits, 137);
  EXPECT_FALSE(laser.last_scan_used_bullet());
}

TEST(Laser, AngledWallReadsDistanceOverCosineOfRelativeBearing) {
  const double d = 3.0, a = deg_to_rad(25.0), t = 0.1, half_len = 4.0;
  WorldDesc desc;
  desc.models.push_back(box("wall", (d + t / 2) * std::cos(a), (d + t / 2) * std::sin(a), a, t, 2 * half_len));
  World w(desc);
  Laser laser(w, exact_config(), 1);
  LaserScan s;
  // the laser itself turned by 10°: bearings are in L, the wall's angle is in W
  const double yaw = deg_to_rad(10.0);
  laser.scan(pose(0, 0, 0.3, yaw), 0.0, s);
  EXPECT_NEAR(s.origin_W.yaw, yaw, 1e-12);
  int hits = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double rel = s.bearing_rad[i] + yaw - a;
    const bool on_wall = std::cos(rel) > 1e-9 && std::abs(d * std::tan(rel)) < half_len && d / std::cos(rel) < 8.0;
    if (std::abs(std::abs(d * std::tan(rel)) - half_len) < 1e-3) continue;  // grazing the wall's end
    if (on_wall) {
      EXPECT_NEAR(s.range_m[i], d / std::cos(rel), kExact) << "bearing " << s.bearing_rad[i];
      ++hits;
    } else {
      EXPECT_EQ(s.range_m[i], 8.0);
    }
  }
  EXPECT_GT(hits, 100);
}

TEST(Laser, CylinderMatchesRayCircleIntersection) {
  const double cx = 3.0, cy = 1.0, r = 0.4;
  WorldDesc desc;
  desc.models.push_back(cylinder("post", cx, cy, r));
  World w(desc);
  Laser laser(w, exact_config(721), 1);
  LaserScan s;
  laser.scan(kLaserPose, 0.0, s);
  int hits = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double b = s.bearing_rad[i];
    // distance from the centre to the ray's line, and along it
    const double along = cx * std::cos(b) + cy * std::sin(b);
    const double perp = -cx * std::sin(b) + cy * std::cos(b);
    if (std::abs(std::abs(perp) - r) < 1e-4) continue;  // grazing
    if (along > 0 && std::abs(perp) < r) {
      EXPECT_NEAR(s.range_m[i], along - std::sqrt(r * r - perp * perp), kExact) << "bearing " << b;
      ++hits;
    } else {
      EXPECT_EQ(s.range_m[i], 8.0);
    }
  }
  // the post spans 2·asin(0.4/√10) = 14.5°: 58 readings at 0.25°
  EXPECT_NEAR(hits, 58, 1);
}

TEST(Laser, BoxCornerMatchesSlabIntersection) {
  // a 1 m square turned 45° so that a corner points at the laser
  const double cx = 2.5, cy = 0.0, side = 1.0, yaw = kPi / 4;
  WorldDesc desc;
  desc.models.push_back(box("crate", cx, cy, yaw, side, side));
  World w(desc);
  Laser laser(w, exact_config(721), 1);
  LaserScan s;
  laser.scan(kLaserPose, 0.0, s);
  int hits = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double b = s.bearing_rad[i];
    // slab method in the box's own frame
    const double c = std::cos(-yaw), sn = std::sin(-yaw);
    const double ox = c * (0 - cx) - sn * (0 - cy), oy = sn * (0 - cx) + c * (0 - cy);
    const double dx = c * std::cos(b) - sn * std::sin(b), dy = sn * std::cos(b) + c * std::sin(b);
    double t0 = 0, t1 = 1e9;
    bool miss = false;
    for (auto [o, dd] : {std::pair{ox, dx}, std::pair{oy, dy}}) {
      if (std::abs(dd) < 1e-15) {
        if (std::abs(o) > side / 2) miss = true;
        continue;
      }
      double ta = (-side / 2 - o) / dd, tb = (side / 2 - o) / dd;
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta), t1 = std::min(t1, tb);
    }
    if (t0 > t1) miss = true;
    if (!miss && t1 - t0 < 1e-3) continue;  // grazing a corner
    if (!miss) {
      EXPECT_NEAR(s.range_m[i], t0, kExact) << "bearing " << b;
      ++hits;
    } else {
      EXPECT_EQ(s.range_m[i], 8.0);
    }
  }
  EXPECT_GT(hits, 40);
  // straight ahead the ray meets the corner itself, at 2.5 − √2/2
  EXPECT_NEAR(s.range_m[360], cx - side / std::sqrt(2.0), kExact);
}

TEST(Laser, BeyondMaxRangeReadsMax) {
  WorldDesc desc;
  desc.models.push_back(box("far", 9.0, 0.0, 0.0, 0.2, 40.0));
  World w(desc);
  Laser laser(w, exact_config(), 1);
  LaserScan s;
  laser.scan(kLaserPose, 0.0, s);
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_EQ(s.range_m[i], 8.0);
    EXPECT_EQ(s.hit_model[i], -1);
  }
  // the 80 m mode sees it, at 8.9 / cos(bearing)
  LaserConfig far = exact_config();
  far.max_range_m = 80.0;
  Laser laser80(w, far, 1);
  laser80.scan(kLaserPose, 0.0, s);
  EXPECT_NEAR(s.range_m[90], 8.9, kExact);
  EXPECT_NEAR(s.range_m[60], 8.9 / std::cos(deg_to_rad(30)), kExact);
}

TEST(Laser, IntensityExactlyWhereTheRetroSurfaceIs) {
  // a plain wall at x = 3 with a reflective strip (|y| ≤ 0.25, retro 2) on its face, one link
  const double face = 3.0, strip_t = 0.02, strip_half = 0.25;
  Eigen::Isometry3d X_strip = Eigen::Isometry3d::Identity();
  X_strip.translation() = Eigen::Vector3d(-0.1 - strip_t / 2, 0.0, 0.0);
  WorldDesc desc;
  desc.models.push_back(model("wall", pose(face + 0.1, 0.0, 0.5, 0.0),
                              {box_collision(0.2, 6.0, 1.0, 0.0), box_collision(strip_t, 2 * strip_half, 1.0, 2.0, X_strip)}));
  World w(desc);
  Laser laser(w, exact_config(721), 1);
  LaserScan s;
  laser.scan(kLaserPose, 0.0, s);
  int bright = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double b = s.bearing_rad[i];
    if (std::cos(b) < 0.3) continue;
    const double x_strip = face - strip_t;
    const double y_at_strip = x_strip * std::tan(b);
    if (std::abs(std::abs(y_at_strip) - strip_half) < 1e-3) continue;  // the strip's edges
    if (std::abs(y_at_strip) < strip_half) {
      EXPECT_EQ(s.intensity[i], 2.0) << b;
      EXPECT_NEAR(s.range_m[i], x_strip / std::cos(b), kExact);
      ++bright;
    } else {
      EXPECT_EQ(s.intensity[i], 0.0) << b;
      if (face * std::abs(std::tan(b)) < 3.0 - 1e-3) {
        EXPECT_NEAR(s.range_m[i], face / std::cos(b), kExact);
      }
    }
    if (face * std::abs(std::tan(b)) < 3.0 - 1e-3) {
      EXPECT_EQ(s.hit_model[i], 0);
    }
  }
  // 2·atan(0.25/2.98) = 9.59°: 38 or 39 readings at 0.25°
  EXPECT_NEAR(bright, 38, 1);
}

TEST(Laser, NeverSeesTheRobotsOwnGroup) {
  WorldDesc desc;
  desc.models.push_back(box("wall", 2.1, 0.0, 0.0, 0.2, 10.0));
  World w(desc);
  // a robot body around the laser, in the robot's group
  btBoxShape shell(btVector3(0.3, 0.3, 0.3));
  btCollisionObject robot;
  robot.setCollisionShape(&shell);
  robot.setWorldTransform(to_bt(kLaserPose));
  w.bullet().addCollisionObject(&robot, kGroupRobot, kGroupStatic | kGroupDynamic | kGroupFloor);
  w.bump_structure_version();
  for (bool bullet : {false, true}) {
    LaserConfig c = exact_config();
    c.use_bullet_raytest = bullet;
    Laser laser(w, c, 1);
    LaserScan s;
    laser.scan(kLaserPose, 0.0, s);
    EXPECT_EQ(laser.last_scan_used_bullet(), bullet);
    EXPECT_NEAR(s.range_m[90], 2.0, bullet ? 0.05 : kExact);
    for (std::size_t i = 0; i < s.size(); ++i) EXPECT_GT(s.range_m[i], 1.9);
  }
  w.bullet().removeCollisionObject(&robot);
}

TEST(Laser, MovingBodySeenWhereItIsThisStep) {
  WorldConfig wc;
  wc.gravity_mps2 = 0.0;
  wc.add_ground = false;
  WorldDesc desc;
  desc.models.push_back(model("cart", pose(3.0, -1.0, 0.5, 0.0), {box_collision(0.4, 0.4, 1.0)}, false, 2.0));
  World w(desc, wc);
  btRigidBody* cart = w.bodies()[0].rigid;
  ASSERT_NE(cart, nullptr);
  cart->setActivationState(DISABLE_DEACTIVATION);
  cart->setLinearVelocity(btVector3(0.0, 1.0, 0.0));
  Laser laser(w, exact_config(721), 1);
  LaserScan s;
  for (int step = 0; step < 3; ++step) {
    for (int k = 0; k < 24; ++k) w.step(1.0 / 240);  // 0.1 s: the cart moves 0.1 m
    const btVector3 p = cart->getWorldTransform().getOrigin();
    laser.scan(kLaserPose, w.time_s(), s);
    int hits = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const double t = ray_box(0, 0, s.bearing_rad[i], p.x(), p.y(), 0.0, 0.4, 0.4);
      if (std::isnan(t)) continue;
      if (std::isfinite(t)) {
        EXPECT_NEAR(s.range_m[i], t, kExact) << "step " << step << " bearing " << s.bearing_rad[i];
        ++hits;
      } else {
        EXPECT_EQ(s.range_m[i], 8.0);
      }
    }
    EXPECT_GT(hits, 20);
  }
}

TEST(Laser, TippedLaserFallsBackToBulletRays) {
  WorldDesc desc;
  desc.models.push_back(box("wall", 2.1, 0.0, 0.0, 0.2, 10.0));
  World w(desc);
  Laser laser(w, exact_config(), 1);
  LaserScan s;
  // pitched down by 3° about the laser's y axis: the centre ray meets x = 2 at 2 / cos 3°
  Eigen::Isometry3d X = kLaserPose;
  X.linear() = Eigen::AngleAxisd(deg_to_rad(3.0), Eigen::Vector3d::UnitY()).toRotationMatrix();
  laser.scan(X, 0.0, s);
  EXPECT_TRUE(laser.last_scan_used_bullet());
  EXPECT_NEAR(s.range_m[90], 2.0 / std::cos(deg_to_rad(3.0)), 0.05);
}

TEST(Laser, NoiseIsSeededAndHasTheConfiguredSigma) {
  WorldDesc desc;
  desc.models.push_back(box("wall", 2.1, 0.0, 0.0, 0.2, 4.0));
  World w(desc);
  LaserConfig c;  // the default: σ 5 mm, quantised to 1 mm
  EXPECT_EQ(c.noise_sigma_m, 0.005);
  c.noise_sigma_m = 0.02;
  Laser a(w, c, 42), b(w, c, 42), other(w, c, 43);
  LaserScan sa, sb, so;
  double sum = 0, sum2 = 0;
  int n = 0;
  bool differs = false;
  for (int k = 0; k < 200; ++k) {
    a.scan(kLaserPose, 0.1 * k, sa);
    b.scan(kLaserPose, 0.1 * k, sb);
    other.scan(kLaserPose, 0.1 * k, so);
    ASSERT_EQ(sa.range_m, sb.range_m);
    if (sa.range_m != so.range_m) differs = true;
    for (std::size_t i = 0; i < sa.size(); ++i) {
      if (sa.hit_model[i] != 0) continue;
      const double err = sa.range_m[i] - 2.0 / std::cos(sa.bearing_rad[i]);
      // quantised to whole millimetres
      EXPECT_NEAR(sa.range_m[i] * 1000.0, std::round(sa.range_m[i] * 1000.0), 1e-6);
      sum += err, sum2 += err * err, ++n;
    }
  }
  EXPECT_TRUE(differs);
  ASSERT_GT(n, 10000);
  const double mean = sum / n, sigma = std::sqrt(sum2 / n - mean * mean);
  // σ of the estimate ≈ σ/√(2n) ≈ 0.5 %: 3 % is six of those; the 1 mm rounding adds 0.3 mm²/12
  EXPECT_NEAR(sigma, std::sqrt(0.02 * 0.02 + 1e-6 / 12), 0.03 * 0.02);
  EXPECT_NEAR(mean, 0.0, 4 * 0.02 / std::sqrt(double(n)));
}

TEST(Laser, NoiseNeverLeavesZeroToMax) {
  WorldDesc desc;
  desc.models.push_back(box("near", 0.05, 0.0, 0.0, 0.02, 4.0));
  desc.models.push_back(box("far", -7.99, 0.0, 0.0, 0.02, 40.0));
  World w(desc);
  LaserConfig c;
  c.fov_rad = 2 * kPi;
  c.samples = 360;
  c.noise_sigma_m = 0.5;
  Laser laser(w, c, 7);
  LaserScan s;
  for (int k = 0; k < 20; ++k) {
    laser.scan(kLaserPose, 0.0, s);
    for (double r : s.range_m) {
      EXPECT_GE(r, 0.0);
      EXPECT_LE(r, 8.0);
    }
  }
}

TEST(LaserConfig, BadValuesAreRejected) {
  auto bad = [](auto edit) {
    LaserConfig c;
    edit(c);
    EXPECT_THROW(c.validate("robot.yaml", 3), InputError);
  };
  bad([](LaserConfig& c) { c.samples = 0; });
  bad([](LaserConfig& c) { c.fov_rad = 0.0; });
  bad([](LaserConfig& c) { c.fov_rad = -1.0; });
  bad([](LaserConfig& c) { c.fov_rad = deg_to_rad(361.0); });
  bad([](LaserConfig& c) { c.max_range_m = 0.0; });
  bad([](LaserConfig& c) { c.noise_sigma_m = -0.001; });
  LaserConfig ok;
  EXPECT_NO_THROW(ok.validate());
  WorldDesc d;
  World w(d);
  LaserConfig zero;
  zero.samples = 0;
  EXPECT_THROW(Laser(w, zero, 1), InputError);
}

TEST(LaserConfig, FromYamlIsStrictAndNamesTheLine) {
  const auto n = load_yaml_string("samples: 361\nfov_deg: 180\nmax_range_m: 8.191\nnoise_sigma_m: 0\n", "l.yaml");
  const LaserConfig c = LaserConfig::from_yaml(n, "l.yaml");
  EXPECT_EQ(c.samples, 361);
  EXPECT_NEAR(c.fov_rad, kPi, 1e-15);
  EXPECT_EQ(c.max_range_m, 8.191);
  EXPECT_EQ(c.noise_sigma_m, 0.0);
  EXPECT_INPUT_ERROR(LaserConfig::from_yaml(load_yaml_string("samples: 181\nfov_degs: 180\n", "l.yaml"), "l.yaml"), "l.yaml", 2,
                     "fov_degs")
      << "unknown key accepted";
  for (const char* text : {"samples: 0\n", "fov_deg: 400\n", "fov_deg: 0\n", "max_range_m: 0\n", "noise_sigma_m: -1\n"}) {
    EXPECT_THROW(LaserConfig::from_yaml(load_yaml_string(text, "l.yaml"), "l.yaml"), InputError) << text;
  }
}

}  // namespace
}  // namespace fuselab
