#include "sensors/ptz_camera.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "core/rng.h"
#include "render/renderer.h"
#include "support/expect_input_error.h"

namespace fuselab {
namespace {

TEST(PtzCamera, FieldOfViewFollowsTheZoomFormula) {
  PtzCamera ptz;
  EXPECT_NEAR(rad_to_deg(ptz.hfov_rad()), 45.0, 1e-12);
  EXPECT_NEAR(rad_to_deg(ptz.hfov_for_zoom(ptz.config().zoom_max)), 1.97, 0.005);  // docs/robot.md: full zoom
  // F = 22.8 by the formula: 2·atan(0.41421356/22.8) = 2.0816°.
  EXPECT_NEAR(rad_to_deg(ptz.hfov_for_zoom(22.8)), 2.0816, 1e-4);
  EXPECT_NEAR(ptz.zoom_for_hfov(ptz.hfov_for_zoom(7.3)), 7.3, 1e-12);
  // Vertical fov of a 320×240 image: 2·atan(tan(22.5°)·3/4).
  EXPECT_NEAR(ptz.vfov_rad(), 2 * std::atan(std::tan(deg_to_rad(22.5)) * 0.75), 1e-12);
}

TEST(PtzCamera, MovesAtRatedSpeedsAndStopsAtTargets) {
  PtzCamera ptz;
  ptz.set_target_pan(deg_to_rad(90));
  ptz.set_target_tilt(deg_to_rad(-30));
  ptz.set_target_zoom(11.0);
  ptz.update(0.5);
  EXPECT_NEAR(rad_to_deg(ptz.pan_rad()), 45.0, 1e-9);    // 90 °/s
  EXPECT_NEAR(rad_to_deg(ptz.tilt_rad()), -30.0, 1e-9);  // 69 °/s · 0.5 s = 34.5° > 30°: arrived
  EXPECT_NEAR(ptz.zoom(), 6.0, 1e-12);                   // 10 /s
  EXPECT_FALSE(ptz.at_target());
  ptz.update(0.5);
  EXPECT_NEAR(rad_to_deg(ptz.pan_rad()), 90.0, 1e-9);
  EXPECT_DOUBLE_EQ(ptz.zoom(), 11.0);
  EXPECT_TRUE(ptz.at_target());
}

TEST(PtzCamera, NeverExceedsItsSpeedsUnderRandomCommands) {
  PtzCamera ptz;
  Rng rng(3);
  const auto& c = ptz.config();
  for (int i = 0; i < 5000; ++i) {
    if (i % 7 == 0) {
      ptz.set_target_pan(rng.uniform(-3, 3));
      ptz.set_target_tilt(rng.uniform(-2, 2));
      ptz.set_target_zoom(rng.uniform(1, c.zoom_max));
    }
    const double dt = rng.uniform(0.0, 0.2);
    const double p0 = ptz.pan_rad(), t0 = ptz.tilt_rad(), z0 = ptz.zoom();
    ptz.update(dt);
    ASSERT_LE(std::abs(ptz.pan_rad() - p0), c.pan_speed_radps * dt * (1 + 1e-12));
    ASSERT_LE(std::abs(ptz.tilt_rad() - t0), c.tilt_speed_radps * dt * (1 + 1e-12));
    ASSERT_LE(std::abs(ptz.zoom() - z0), c.zoom_rate_per_s * dt * (1 + 1e-12) + 1e-12);
    ASSERT_GE(ptz.pan_rad(), c.pan_min_rad);
    ASSERT_LE(ptz.pan_rad(), c.pan_max_rad);
    ASSERT_GE(ptz.tilt_rad(), c.tilt_min_rad);
    ASSERT_LE(ptz.tilt_rad(), c.tilt_max_rad);
    ASSERT_GE(ptz.zoom(), 1.0);
  }
}

TEST(PtzCamera, TargetsAreClampedToTheVcc4Limits) {
  PtzCamera ptz;
  ptz.set_target_pan(deg_to_rad(150));
  ptz.set_target_tilt(deg_to_rad(-60));
  EXPECT_NEAR(rad_to_deg(ptz.target_pan_rad()), 98.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(ptz.target_tilt_rad()), -30.0, 1e-9);
  ptz.set_target_tilt(deg_to_rad(95));
  EXPECT_NEAR(rad_to_deg(ptz.target_tilt_rad()), 88.0, 1e-9);
}

TEST(PtzCamera, ZoomBelowOneOrZeroIsRejected) {
  PtzCamera ptz;
  EXPECT_THROW(ptz.set_target_zoom(0.0), InputError);
  EXPECT_THROW(ptz.set_target_zoom(0.5), InputError);
  EXPECT_THROW(ptz.set_target_zoom(30.0), InputError);
  EXPECT_THROW(ptz.set_target_zoom(std::nan("")), InputError);
  PtzConfig c;
  c.initial_zoom = 0.0;
  EXPECT_THROW(PtzCamera{c}, InputError);
}

TEST(PtzCamera, ConfigFromYamlIsStrictAndValidated) {
  const std::string file = "ptz.yaml";
  {
    YamlMap m(load_yaml_string("pan_max_deg: 90\nwidth: 160\nheight: 120\nframe_rate_hz: 5\n", file), file);
    const PtzConfig c = PtzConfig::from_yaml(m);
    EXPECT_NEAR(rad_to_deg(c.pan_max_rad), 90.0, 1e-12);
    EXPECT_EQ(c.width, 160);
    EXPECT_EQ(c.height, 120);
    EXPECT_DOUBLE_EQ(c.frame_rate_hz, 5.0);
  }
  auto fails_at = [&](const std::string& text, int line) {
    YamlMap m(load_yaml_string(text, file), file);
    EXPECT_INPUT_ERROR(PtzConfig::from_yaml(m), file, line, "") << text;
  };
  fails_at("width: 0\n", 1);
  fails_at("height: 120\nwidth: 5000\n", 2);
  fails_at("initial_zoom: 0\n", 1);
  fails_at("zoom: 2\n", 1);  // unknown key
}

TEST(PtzCamera, CameraPoseThroughTheMount) {
  PtzMount mount;
  mount.X_RP = Eigen::Translation3d(0.1, 0.0, 0.3) * Eigen::Isometry3d::Identity();
  mount.X_PT = Eigen::Translation3d(0.05, 0.0, 0.05) * Eigen::Isometry3d::Identity();
  PtzCamera ptz;
  ptz.set_target_pan(deg_to_rad(90));
  ptz.set_target_tilt(deg_to_rad(30));
  ptz.snap_to_targets();
  const Eigen::Isometry3d X_RC = ptz.X_RC(mount);
  // Panned left by 90°: the tilt joint sits at (0.1, 0.05, 0.35); the optical axis points left and up 30°.
  EXPECT_TRUE(X_RC.translation().isApprox(Eigen::Vector3d(0.1, 0.05, 0.35), 1e-12));
  const Eigen::Vector3d x_axis = X_RC.linear().col(0);
  EXPECT_TRUE(x_axis.isApprox(Eigen::Vector3d(0, std::cos(deg_to_rad(30)), std::sin(deg_to_rad(30))), 1e-12));
  const Eigen::Vector3d z_axis = X_RC.linear().col(2);
  EXPECT_GT(z_axis.z(), 0.8);  // camera up stays up
}

// The centre and width of the pure-red pixels of an image (unit: pixels).
struct RedBlob {
  double cx = 0, cy = 0;
  int x0 = 1 << 30, x1 = -1;
  int count = 0;
};
RedBlob red_blob(const Image& img) {
  RedBlob b;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const auto p = img.pixel(x, y);
      if (p[0] > 60 && p[1] < p[0] / 4 && p[2] < p[0] / 4) {
        ++b.count;
        b.cx += x + 0.5;
        b.cy += y + 0.5;
        b.x0 = std::min(b.x0, x);
        b.x1 = std::max(b.x1, x);
      }
    }
  if (b.count) b.cx /= b.count, b.cy /= b.count;
  return b;
}

TEST(PtzCamera, RenderedFramesFollowPanTiltAndZoom) {
  // Head at the robot origin, 0.4 m up; a red box 6 m straight ahead at camera height.
  PtzMount mount;
  mount.X_RP = Eigen::Translation3d(0, 0, 0.4) * Eigen::Isometry3d::Identity();
  SceneItem box;
  box.geometry.box_size = {0.1, 0.2, 0.2};
  box.X_WG = Eigen::Translation3d(6.05, 0, 0.4) * Eigen::Isometry3d::Identity();
  box.color = {1, 0, 0, 1};
  Renderer renderer;
  auto frame = [&](const PtzCamera& ptz) {
    return red_blob(renderer.render({box}, CameraView::perspective(ptz.X_RC(mount), ptz.hfov_rad(), 320, 240)));
  };
  PtzCamera ptz;
  const double f = 160.0 / std::tan(deg_to_rad(22.5));
  const RedBlob centre = frame(ptz);
  EXPECT_NEAR(centre.cx, 160, 1.0);
  EXPECT_NEAR(centre.cy, 120, 1.0);
  ptz.set_target_pan(deg_to_rad(12));  // pan left: the box moves right by f·tan(12°)
  ptz.snap_to_targets();
  EXPECT_NEAR(frame(ptz).cx - 160, f * std::tan(deg_to_rad(12)), 1.5);
  ptz.set_target_pan(0);
  ptz.set_target_tilt(deg_to_rad(10));  // tilt up: the box moves down by f·tan(10°)
  ptz.snap_to_targets();
  EXPECT_NEAR(frame(ptz).cy - 120, f * std::tan(deg_to_rad(10)), 1.5);
  ptz.set_target_tilt(0);
  ptz.set_target_zoom(3.0);  // zoom in: larger by tan(22.5°)/tan(hfov(3)/2) = 3
  ptz.snap_to_targets();
  const RedBlob zoomed = frame(ptz);
  const double ratio = std::tan(deg_to_rad(22.5)) / std::tan(0.5 * ptz.hfov_rad());
  EXPECT_NEAR(ratio, 3.0, 1e-12);
  EXPECT_NEAR(static_cast<double>(zoomed.x1 - zoomed.x0 + 1) / (centre.x1 - centre.x0 + 1), ratio, 0.1 * ratio);
}

}  // namespace
}  // namespace fuselab
