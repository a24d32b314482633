#include "sensors/camera_id.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/rng.h"

namespace fuselab {
namespace {

// A PTZ head 0.1 m ahead of the axle; the camera 0.33 m above the floor.
PtzMount test_mount() {
  PtzMount m;
  m.X_RP = Eigen::Translation3d(0.10, 0.0, 0.25) * Eigen::Isometry3d::Identity();
  m.X_PT = Eigen::Translation3d(0.0, 0.0, 0.08) * Eigen::Isometry3d::Identity();
  return m;
}

struct LookScene {
  std::vector<SceneItem> scene;
  Eigen::Isometry3d X_WR = Eigen::Isometry3d::Identity();
  FiducialDetection detection;
};

// A beacon (radius 0.1 m, bands 0.45 m centred 0.3 m up: CameraIdConfig's defaults) `range` metres
// (to its surface) from the robot at `bearing`, a grey wall behind it.
LookScene make_setup(int id, double range, double bearing, Rng& rng) {
  LookScene s;
  s.X_WR = Eigen::Translation3d(rng.uniform(-5, 5), rng.uniform(-5, 5), 0.0) *
           Eigen::AngleAxisd(rng.uniform(-kPi, kPi), Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d dir_R(std::cos(bearing), std::sin(bearing), 0.0);
  SceneItem beacon;
  beacon.geometry.type = GeometryType::kCylinder;
  beacon.geometry.radius = 0.1;
  beacon.geometry.length = 0.45;
  beacon.fiducial_id = id;
  beacon.X_WG = Eigen::Translation3d(s.X_WR * (dir_R * (range + 0.1) + Eigen::Vector3d(0, 0, 0.3))) *
                Eigen::Isometry3d::Identity();
  SceneItem wall;
  wall.geometry.box_size = {0.2, 5.0, 2.0};
  wall.X_WG = s.X_WR * Eigen::Translation3d(dir_R * (range + 1.5) + Eigen::Vector3d(0, 0, 1.0)) *
              Eigen::AngleAxisd(bearing, Eigen::Vector3d::UnitZ());
  s.scene = {beacon, wall};
  s.detection.range_m = range;
  s.detection.bearing_rad = bearing;
  s.detection.width_m = 0.18;  // the laser's chord is a little under the diameter
  return s;
}

// Runs one look to its end with 50 ms ticks; returns the result.
CameraIdResult look(CameraIdentifier& cid, const LookScene& s, int max_ticks = 400) {
  cid.request(s.detection);
  for (int i = 0; i < max_ticks; ++i) {
    cid.update(0.05, s.scene, s.X_WR);
    auto r = cid.take_results();
    if (!r.empty()) return r.front();
  }
  ADD_FAILURE() << "look did not end";
  return {};
}

TEST(CameraId, ReadsEveryIdAtOneToEightMetresAndNeverAWrongOne) {
  Renderer renderer;
  Rng rng(11);
  int tries = 0, right = 0, wrong = 0;
  for (int id = 0; id < 64; ++id)
    for (int d = 1; d <= 8; ++d) {
      PtzCamera ptz;
      CameraIdentifier cid(ptz, renderer, test_mount());
      const double range = std::clamp(d + rng.uniform(-0.3, 0.3), 1.0, 8.0);
      const LookScene s = make_setup(id, range, rng.uniform(deg_to_rad(-80), deg_to_rad(80)), rng);
      const CameraIdResult r = look(cid, s);
      ++tries;
      if (r.confident && r.detection.id == id) ++right;
      if (r.confident && r.detection.id != id) ++wrong;
      if (r.confident) {
        EXPECT_TRUE(r.detection.id_from_camera);
        EXPECT_GT(r.confidence, 0.5);
      }
    }
  EXPECT_EQ(wrong, 0);
  EXPECT_GE(right, 0.99 * tries) << right << " of " << tries;
}

TEST(CameraId, HeadTurnsAtItsRatedSpeedBeforeReading) {
  Renderer renderer;
  Rng rng(5);
  PtzCamera ptz;
  CameraIdentifier cid(ptz, renderer, test_mount());
  const LookScene s = make_setup(27, 3.0, deg_to_rad(80), rng);
  cid.request(s.detection);
  double prev_pan = ptz.pan_rad(), prev_tilt = ptz.tilt_rad();
  int ticks = 0;
  std::vector<CameraIdResult> res;
  while (res.empty() && ticks < 400) {
    cid.update(0.05, s.scene, s.X_WR);
    ++ticks;
    ASSERT_LE(std::abs(ptz.pan_rad() - prev_pan), deg_to_rad(90) * 0.05 + 1e-12);
    ASSERT_LE(std::abs(ptz.tilt_rad() - prev_tilt), deg_to_rad(69) * 0.05 + 1e-12);
    prev_pan = ptz.pan_rad();
    prev_tilt = ptz.tilt_rad();
    res = cid.take_results();
  }
  ASSERT_EQ(res.size(), 1u);
  EXPECT_TRUE(res[0].confident);
  EXPECT_EQ(res[0].detection.id, 27);
  // The camera is 0.1 m ahead of the axle: pan ≈ 80.5°, reached no sooner than 80.5°/(90°/s).
  EXPECT_GE(res[0].duration_s, 80.0 / 90.0);
  EXPECT_GE(res[0].frames, 2);
}

TEST(CameraId, BeaconHiddenAboveTheLaserPlaneGetsNoId) {
  Renderer renderer;
  Rng rng(9);
  for (int id : {0, 21, 27, 42, 63}) {
    PtzCamera ptz;
    CameraIdentifier cid(ptz, renderer, test_mount());
    LookScene s = make_setup(id, 4.0, deg_to_rad(20), rng);
    // A grey box halfway, from 0.28 m up (the laser plane at ~0.26 m passes under it).
    SceneItem box;
    box.geometry.box_size = {0.3, 1.0, 1.0};
    const Eigen::Vector3d dir_R(std::cos(deg_to_rad(20)), std::sin(deg_to_rad(20)), 0.0);
    box.X_WG = s.X_WR * Eigen::Translation3d(dir_R * 2.0 + Eigen::Vector3d(0, 0, 0.78)) *
               Eigen::AngleAxisd(deg_to_rad(20), Eigen::Vector3d::UnitZ());
    s.scene.push_back(box);
    const CameraIdResult r = look(cid, s);
    EXPECT_FALSE(r.confident) << "id " << id << " read as " << r.detection.id;
    EXPECT_EQ(r.detection.id, -1);
    EXPECT_FALSE(r.reason.empty());
  }
}

TEST(CameraId, NoBeaconAtThePatchGivesNoId) {
  Renderer renderer;
  Rng rng(4);
  PtzCamera ptz;
  CameraIdentifier cid(ptz, renderer, test_mount());
  LookScene s = make_setup(5, 3.0, 0.3, rng);
  s.scene.erase(s.scene.begin());  // only the wall is left
  const CameraIdResult r = look(cid, s);
  EXPECT_FALSE(r.confident);
  EXPECT_EQ(r.detection.id, -1);
}

TEST(CameraId, QueuedRequestsAreAnsweredInOrder) {
  Renderer renderer;
  Rng rng(8);
  PtzCamera ptz;
  CameraIdentifier cid(ptz, renderer, test_mount());
  LookScene a = make_setup(12, 2.5, deg_to_rad(-40), rng);
  LookScene b = make_setup(50, 4.0, deg_to_rad(35), rng);
  // Same robot pose for both beacons.
  b.X_WR = a.X_WR;
  const LookScene b2 = [&] {
    LookScene t = b;
    const Eigen::Vector3d dir_R(std::cos(deg_to_rad(35)), std::sin(deg_to_rad(35)), 0.0);
    t.scene[0].X_WG = Eigen::Translation3d(a.X_WR * (dir_R * 4.1 + Eigen::Vector3d(0, 0, 0.3))) * Eigen::Isometry3d::Identity();
    return t;
  }();
  std::vector<SceneItem> scene = {a.scene[0], b2.scene[0]};
  cid.request(a.detection);
  cid.request(b2.detection);
  std::vector<CameraIdResult> all;
  for (int i = 0; i < 400 && all.size() < 2; ++i) {
    cid.update(0.05, scene, a.X_WR);
    for (auto& r : cid.take_results()) all.push_back(r);
  }
  ASSERT_EQ(all.size(), 2u);
  EXPECT_TRUE(all[0].confident);
  EXPECT_EQ(all[0].detection.id, 12);
  EXPECT_TRUE(all[1].confident);
  EXPECT_EQ(all[1].detection.id, 50);
  EXPECT_FALSE(cid.busy());
}

}  // namespace
}  // namespace fuselab
