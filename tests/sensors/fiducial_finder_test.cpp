// FiducialFinder: a beacon at a known place is found there; walls in front hide it, walls behind do
// not; two side by side are two; bright non-fiducial surfaces are patches without an id.
#include "sensors/fiducial_finder.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "sensors/laser.h"
#include "support/test_worlds.h"

namespace fuselab {
namespace {

using test::pose;

ModelDesc model(const std::string& name, const Eigen::Isometry3d& X, const Geometry& g, double retro,
                std::optional<int> fid = std::nullopt) {
  ModelDesc m;
  m.name = name;
  m.X_WM = X;
  m.fiducial_id = fid;
  LinkDesc l;
  CollisionDesc c;
  c.geometry = g;
  c.laser_retro = retro;
  l.collisions.push_back(c);
  m.links.push_back(l);
  return m;
}

ModelDesc beacon(int id, double x, double y, double r = 0.1) {
  Geometry g;
  g.type = GeometryType::kCylinder;
  g.radius = r;
  g.length = 1.0;
  return model("beacon" + std::to_string(id), pose(x, y, 0.5), g, 2.0, id);
}

ModelDesc wall(const std::string& name, double x, double y, double yaw, double len, double retro = 0.0) {
  Geometry g;
  g.type = GeometryType::kBox;
  g.box_size = Eigen::Vector3d(0.1, len, 1.0);
  return model(name, pose(x, y, 0.5, yaw), g, retro);
}

const Eigen::Isometry3d kLaser = pose(0.0, 0.0, 0.3);

struct Rig {
  explicit Rig(const WorldDesc& d, LaserConfig lc = {}) : world(d), laser(world, lc, 3), finder(world, FiducialConfig{}) {}
  std::vector<FiducialDetection> look(std::vector<BrightPatch>* patches = nullptr) {
    laser.scan(kLaser, 0.0, scan);
    std::vector<FiducialDetection> out;
    finder.find(scan, kLaser, out, patches);
    return out;
  }
  World world;
  Laser laser;
  FiducialFinder finder;
  LaserScan scan;
};

TEST(FiducialFinder, BeaconAtAKnownPlaceIsFoundThere) {
  const double bx = 4.0, by = 1.5, r = 0.1;
  WorldDesc d;
  d.models.push_back(beacon(7, bx, by, r));
  LaserConfig lc;
  lc.samples = 361;  // 0.5°, default noise (5 mm) and 1 mm quantisation
  Rig rig(d, lc);
  const auto found = rig.look();
  ASSERT_EQ(found.size(), 1u);
  const double dist = std::hypot(bx, by);
  EXPECT_EQ(found[0].id, 7);
  EXPECT_NEAR(found[0].range_m, dist - r, 0.02);
  EXPECT_NEAR(found[0].bearing_rad, std::atan2(by, bx), deg_to_rad(1.0));
  // the chord between the outermost bright readings is under the diameter
  EXPECT_GT(found[0].width_m, 0.05);
  EXPECT_LT(found[0].width_m, 2 * r + 0.01);
  EXPECT_GE(found[0].last_reading, found[0].first_reading);
  EXPECT_FALSE(found[0].id_from_camera);
}

TEST(FiducialFinder, BeaconBehindAWallIsNotSeen) {
  WorldDesc d;
  d.models.push_back(beacon(3, 5.0, 0.0));
  d.models.push_back(wall("wall", 3.0, 0.0, 0.0, 2.0));
  Rig rig(d);
  EXPECT_TRUE(rig.look().empty());
}

TEST(FiducialFinder, BeaconWithAWallRightBehindItIsSeen) {
  // the wall's face touches the back of the beacon: tracing to max range (Stage) would hit the wall
  WorldDesc d;
  d.models.push_back(beacon(5, 3.0, 0.0, 0.1));
  d.models.push_back(wall("wall", 3.1 + 0.05, 0.0, 0.0, 4.0));
  Rig rig(d);
  const auto found = rig.look();
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].id, 5);
  EXPECT_NEAR(found[0].range_m, 2.9, 0.02);
  EXPECT_NEAR(found[0].bearing_rad, 0.0, deg_to_rad(1.0));
}

TEST(FiducialFinder, TwoSideBySideAreTwo) {
  // two touching beacons: one bright run, split where the hit model changes
  WorldDesc d;
  d.models.push_back(beacon(1, 3.0, 0.1, 0.1));
  d.models.push_back(beacon(2, 3.0, -0.1, 0.1));
  LaserConfig lc;
  lc.samples = 721;
  Rig rig(d, lc);
  const auto found = rig.look();
  ASSERT_EQ(found.size(), 2u);
  // scan order is counter-clockwise: the right one (y < 0) first
  EXPECT_EQ(found[0].id, 2);
  EXPECT_EQ(found[1].id, 1);
  EXPECT_EQ(found[1].first_reading, found[0].last_reading + 1);
  EXPECT_NEAR(found[0].bearing_rad, std::atan2(-0.1, 3.0), deg_to_rad(1.0));
  EXPECT_NEAR(found[1].bearing_rad, std::atan2(0.1, 3.0), deg_to_rad(1.0));
}

TEST(FiducialFinder, BrightSurfacesThatAreNotFiducialsArePatchesWithoutId) {
  WorldDesc d;
  d.models.push_back(wall("mirror", 2.0, -1.0, 0.0, 0.5, 1.5));  // bright, not a fiducial
  d.models.push_back(beacon(9, 2.0, 1.0));
  Rig rig(d);
  std::vector<BrightPatch> patches;
  const auto found = rig.look(&patches);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].id, 9);
  ASSERT_EQ(patches.size(), 1u);
  EXPECT_EQ(patches[0].model_index, 0);
  EXPECT_EQ(patches[0].fiducial_id, -1);
  EXPECT_NEAR(patches[0].bearing_rad, std::atan2(-1.0, 1.95), deg_to_rad(1.0));
  // all patches, with their model index, for the camera mode
  const auto all = all_bright_patches(rig.scan, 1.0);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].model_index, 0);
  EXPECT_EQ(all[1].model_index, 1);
}

TEST(FiducialFinder, BeyondItsRangeOrTooFewReadingsIsNotReported) {
  WorldDesc d;
  d.models.push_back(beacon(4, 9.0, 0.0, 0.3));
  LaserConfig lc;
  lc.max_range_m = 80.0;
  Rig rig(d, lc);
  EXPECT_TRUE(rig.look().empty());  // the laser sees it at 8.7 m, the finder's range is 8 m
  ASSERT_EQ(all_bright_patches(rig.scan, 1.0).size(), 1u);
  FiducialConfig fc;
  fc.max_range_m = 10.0;
  fc.min_readings = 100;
  FiducialFinder picky(rig.world, fc);
  std::vector<FiducialDetection> out;
  picky.find(rig.scan, kLaser, out);
  EXPECT_TRUE(out.empty());
  fc.min_readings = 1;
  FiducialFinder far(rig.world, fc);
  far.find(rig.scan, kLaser, out);
  ASSERT_EQ(out.size(), 1u);
  // the mean of the exact ranges of the readings on the post (readings off its centre are farther)
  double sum = 0;
  int n = 0;
  for (std::size_t i = 0; i < rig.scan.size(); ++i) {
    const double bb = rig.scan.bearing_rad[i], along = 9.0 * std::cos(bb), perp = 9.0 * std::sin(bb);
    if (std::abs(perp) < 0.3) sum += along - std::sqrt(0.09 - perp * perp), ++n;
  }
  ASSERT_EQ(n, out[0].last_reading - out[0].first_reading + 1);
  EXPECT_NEAR(out[0].range_m, sum / n, 0.01);
}

TEST(FiducialConfig, BadValuesAreRejected) {
  FiducialConfig c;
  c.min_readings = 0;
  EXPECT_THROW(c.validate(), InputError);
  c = FiducialConfig{};
  c.max_range_m = -1;
  EXPECT_THROW(c.validate(), InputError);
}

}  // namespace
}  // namespace fuselab
