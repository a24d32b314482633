#include "render/renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <unistd.h>

#include "core/error.h"
#include "support/expect_input_error.h"

namespace fuselab {
namespace {

// Colour of the test box (pure red): easy to segment against the grey floor and blue sky.
const Rgba kRed{1.0f, 0.0f, 0.0f, 1.0f};

SceneItem box_at(const Eigen::Vector3d& p_W, const Eigen::Vector3d& size, const Rgba& color) {
  SceneItem it;
  it.geometry.type = GeometryType::kBox;
  it.geometry.box_size = size;
  it.X_WG.translation() = p_W;
  it.color = color;
  return it;
}

// Bounding box (in pixels) of the pixels where red clearly dominates.
struct Blob {
  int count = 0;
  double cx = 0, cy = 0;
  int x0 = 1 << 30, x1 = -1, y0 = 1 << 30, y1 = -1;
};
Blob red_blob(const Image& img) {
  Blob b;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const auto p = img.pixel(x, y);
      if (p[0] > 60 && p[1] < p[0] / 4 && p[2] < p[0] / 4) {
        ++b.count;
        b.cx += x + 0.5;
        b.cy += y + 0.5;
        b.x0 = std::min(b.x0, x);
        b.x1 = std::max(b.x1, x);
        b.y0 = std::min(b.y0, y);
        b.y1 = std::max(b.y1, y);
      }
    }
  if (b.count) {
    b.cx /= b.count;
    b.cy /= b.count;
  }
  return b;
}

// A camera 1 m above the floor at the origin, looking along +x.
CameraView camera(int w = 320, int h = 240, double hfov_deg = 60.0) {
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.translation() << 0, 0, 1.0;
  return CameraView::perspective(X_WC, deg_to_rad(hfov_deg), w, h);
}

TEST(Renderer, BoxStraightAheadIsAtTheImageCentre) {
  Renderer r;
  const Image img = r.render({box_at({4, 0, 1}, {0.4, 0.4, 0.4}, kRed)}, camera());
  ASSERT_EQ(img.width, 320);
  ASSERT_EQ(img.height, 240);
  const Blob b = red_blob(img);
  ASSERT_GT(b.count, 100);
  EXPECT_NEAR(b.cx, 160.0, 1.0);
  EXPECT_NEAR(b.cy, 120.0, 1.0);
  // The front face (0.4 m at 3.8 m) spans f·0.4/3.8 pixels, f = 160/tan(30°).
  const double f = 160.0 / std::tan(deg_to_rad(30.0));
  EXPECT_NEAR(b.x1 - b.x0 + 1, f * 0.4 / 3.8, 2.0);
}

TEST(Renderer, CameraFrameAxes) {
  // A box to the left (camera +y) appears left of centre; one above (+z) appears above the centre.
  Renderer r;
  const double f = 160.0 / std::tan(deg_to_rad(30.0));
  Blob left = red_blob(r.render({box_at({4, 1, 1}, {0.2, 0.2, 0.2}, kRed)}, camera()));
  EXPECT_NEAR(left.cx, 160.0 - f * 1.0 / 4.0, 2.5);  // centre of the front face is at 3.9 m, the blob in between
  EXPECT_NEAR(left.cy, 120.0, 1.0);
  Blob up = red_blob(r.render({box_at({4, 0, 1.5}, {0.2, 0.2, 0.2}, kRed)}, camera()));
  EXPECT_LT(up.cy, 120.0 - f * 0.5 / 4.0 + 3.0);
  EXPECT_GT(up.cy, 120.0 - f * 0.5 / 3.9 - 3.0);
  EXPECT_NEAR(up.cx, 160.0, 1.0);
}

TEST(Renderer, PanningLeftMovesTheBoxRightByFocalTimesTanPan) {
  // The camera turns left (counter-clockwise about z, as the PTZ pans) by 10°, 20°: a box straight
  // ahead moves right by f·tan(pan) pixels, f = (w/2)/tan(hfov/2).
  Renderer r;
  const double f = 160.0 / std::tan(deg_to_rad(30.0));
  std::vector<SceneItem> s = {box_at({5, 0, 1}, {0.1, 0.1, 0.1}, kRed)};
  for (double pan_deg : {10.0, 20.0}) {
    CameraView v = camera();
    v.X_WC.linear() = Eigen::AngleAxisd(deg_to_rad(pan_deg), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Blob b = red_blob(r.render(s, v));
    EXPECT_NEAR(b.cx - 160.0, f * std::tan(deg_to_rad(pan_deg)), 1.5) << pan_deg;
    EXPECT_NEAR(b.cy, 120.0, 1.0);
  }
}

TEST(Renderer, TiltingUpMovesTheBoxDown) {
  Renderer r;
  const double f = 160.0 / std::tan(deg_to_rad(30.0));
  std::vector<SceneItem> s = {box_at({5, 0, 1}, {0.1, 0.1, 0.1}, kRed)};
  CameraView v = camera();
  // Tilt up = rotation about the camera's y axis by −tilt (x forward rises towards z).
  v.X_WC.linear() = Eigen::AngleAxisd(-deg_to_rad(15.0), Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Blob b = red_blob(r.render(s, v));
  EXPECT_NEAR(b.cy - 120.0, f * std::tan(deg_to_rad(15.0)), 1.5);
  EXPECT_NEAR(b.cx, 160.0, 1.0);
}

TEST(Renderer, NearBoxOccludesFarBox) {
  Renderer r;
  const Rgba green{0.0f, 1.0f, 0.0f, 1.0f};
  // The far box is drawn last and looks larger (55 px half-width against 23), so only the depth test
  // can hide its centre.
  std::vector<SceneItem> s = {box_at({2, 0, 1}, {0.3, 0.3, 0.3}, kRed), box_at({6, 0, 1}, {2.0, 2.0, 2.0}, green)};
  const Image img = r.render(s, camera());
  const auto c = img.pixel(160, 120);
  EXPECT_GT(c[0], 100);
  EXPECT_LT(c[1], 30);
  // Around it, outside the near box's 0.3 m face but inside the far box's, the far box shows.
  const double f = 160.0 / std::tan(deg_to_rad(30.0));
  const int dx = static_cast<int>(f * 0.3 / 1.85 / 2 + 6);  // just right of the near box
  const auto g = img.pixel(160 + dx, 120);
  EXPECT_GT(g[1], 100);
  EXPECT_LT(g[0], 30);
  // Reversed order in the list gives the same image.
  std::vector<SceneItem> rev = {s[1], s[0]};
  EXPECT_EQ(r.render(rev, camera()).rgb, img.rgb);
}

TEST(Renderer, FovChangesSizeByTheRatioOfTangents) {
  Renderer r;
  std::vector<SceneItem> s = {box_at({6, 0, 1}, {0.3, 0.3, 0.3}, kRed)};
  const Blob wide = red_blob(r.render(s, camera(320, 240, 60.0)));
  const Blob narrow = red_blob(r.render(s, camera(320, 240, 20.0)));
  const double expected = std::tan(deg_to_rad(30.0)) / std::tan(deg_to_rad(10.0));
  EXPECT_NEAR(static_cast<double>(narrow.x1 - narrow.x0 + 1) / (wide.x1 - wide.x0 + 1), expected, 0.12 * expected);
}

TEST(Renderer, OverheadOrthographicMapsWorldToPixels) {
  Renderer r;
  // 10 m × 5 m at 20 px/m → 200 × 100; a 1 m box centred at (2, 1) in the rectangle [-5,5]×[-2.5,2.5].
  const CameraView v = CameraView::overhead(-5, -2.5, 5, 2.5, 20.0);
  const Image img = r.render({box_at({2, 1, 0.5}, {1, 1, 1}, kRed)}, v);
  ASSERT_EQ(img.width, 200);
  ASSERT_EQ(img.height, 100);
  const Blob b = red_blob(img);
  EXPECT_NEAR(b.cx, (2 + 5) * 20.0, 0.6);
  EXPECT_NEAR(b.cy, (2.5 - 1) * 20.0, 0.6);  // y north is up in the image
  EXPECT_NEAR(b.x1 - b.x0 + 1, 20, 1);
  EXPECT_NEAR(b.count, 400, 40);
}

TEST(Renderer, RejectsBadViews) {
  Renderer r;
  std::vector<SceneItem> s;
  EXPECT_THROW(r.render(s, camera(0, 240)), InputError);
  EXPECT_THROW(r.render(s, camera(4097, 240)), InputError);
  EXPECT_THROW(r.render(s, camera(320, -1)), InputError);
  EXPECT_THROW(r.render(s, camera(320, 240, 180.0)), InputError);
  EXPECT_THROW(r.render(s, camera(320, 240, 0.0)), InputError);
  CameraView v = camera();
  v.near_m = 0;
  EXPECT_THROW(r.render(s, v), InputError);
  // The extremes that are allowed work.
  EXPECT_EQ(r.render(s, camera(1, 1)).rgb.size(), 3u);
}

TEST(Renderer, MissingOrCorruptMeshIsAnInputErrorNamingTheFile) {
  Renderer r;
  SceneItem it = box_at({3, 0, 1}, {1, 1, 1}, kRed);
  it.geometry.type = GeometryType::kMesh;
  it.geometry.mesh_path = "/nonexistent/robot_part.stl";
  EXPECT_INPUT_ERROR(r.render({it}, camera()), "/nonexistent/robot_part.stl", 0, "");
  const auto bad = std::filesystem::temp_directory_path() / "fuselab_render_corrupt.stl";
  {
    std::ofstream f(bad);
    f << "solid broken\n facet normal 0 0 1\n outer loop\n vertex 0 0\n";
  }
  it.geometry.mesh_path = bad.string();
  EXPECT_THROW(r.render({it}, camera()), InputError);
  std::filesystem::remove(bad);
}

TEST(Renderer, MeshFromFileIsDrawnAndCached) {
  const auto path = std::filesystem::temp_directory_path() / "fuselab_render_tetra.obj";
  {
    std::ofstream f(path);
    // A square facing −x (towards the camera), 1 m × 1 m, in the file's frame centred at the origin.
    f << "v 0 -0.5 -0.5\nv 0 0.5 -0.5\nv 0 0.5 0.5\nv 0 -0.5 0.5\nf 1 2 3\nf 1 3 4\n";
  }
  Renderer r;
  SceneItem it = box_at({5, 0, 1}, {1, 1, 1}, kRed);
  it.geometry.type = GeometryType::kMesh;
  it.geometry.mesh_path = path.string();
  it.geometry.mesh_scale = {1, 0.5, 0.5};
  const Blob b = red_blob(r.render({it}, camera()));
  const double f = 160.0 / std::tan(deg_to_rad(30.0));
  EXPECT_NEAR(b.x1 - b.x0 + 1, f * 0.5 / 5.0, 2.0);
  EXPECT_NEAR(b.cx, 160, 1.0);
  const int n = r.uploaded_mesh_count();
  r.render({it, it}, camera());
  EXPECT_EQ(r.uploaded_mesh_count(), n);
  std::filesystem::remove(path);
}

TEST(Renderer, OneRendererPerThreadGivesIdenticalImages) {
  std::vector<SceneItem> s = {box_at({3, 0.5, 1}, {0.5, 0.5, 0.5}, kRed), box_at({5, -1, 0.5}, {1, 1, 1}, {0.2f, 0.3f, 0.9f, 1.0f})};
  Image a, b;
  std::thread t1([&] {
    Renderer r;
    for (int i = 0; i < 5; ++i) a = r.render(s, camera());
  });
  std::thread t2([&] {
    Renderer r;
    for (int i = 0; i < 5; ++i) b = r.render(s, camera());
  });
  t1.join();
  t2.join();
  Renderer r;
  const Image c = r.render(s, camera());
  EXPECT_EQ(a.rgb, c.rgb);
  EXPECT_EQ(b.rgb, c.rgb);
}

TEST(Renderer, ImageSizeChangesBetweenRenders) {
  Renderer r;
  std::vector<SceneItem> s = {box_at({4, 0, 1}, {0.4, 0.4, 0.4}, kRed)};
  const Blob a = red_blob(r.render(s, camera(160, 120)));
  const Blob b = red_blob(r.render(s, camera(640, 480)));
  EXPECT_NEAR(a.cx, 80, 1);
  EXPECT_NEAR(b.cx, 320, 1);
  EXPECT_NEAR(b.cy, 240, 1);
}

// A scene whose first item is a ground plane is drawn with the plane last (GL_LEQUAL, fewer shaded
// pixels). The image must be the one of the plain order, plane first with GL_LESS: forced here by a
// far-away sphere in front of the list, which keeps every group in scene order.
TEST(Renderer, PlaneDrawnLastGivesTheSameImageAsPlaneFirst) {
  SceneItem plane;
  plane.geometry.type = GeometryType::kPlane;
  plane.geometry.plane_size = {20.0, 20.0};
  std::vector<SceneItem> s = {plane};
  // boxes standing on the floor, and flat boxes whose top faces lie in the floor (exact depth ties)
  s.push_back(box_at({4, 0.5, 0.5}, {1, 1, 1}, kRed));
  s.push_back(box_at({6, -1.5, 0.25}, {0.5, 2, 0.5}, {0.2f, 0.3f, 0.9f, 1.0f}));
  s.push_back(box_at({3, -1, -0.05}, {2, 2, 0.1}, {0.1f, 0.9f, 0.1f, 1.0f}));
  s.push_back(box_at({2, 1.5, -0.5}, {1, 1, 1}, {0.9f, 0.9f, 0.1f, 1.0f}));
  SceneItem far_sphere;
  far_sphere.geometry.type = GeometryType::kSphere;
  far_sphere.geometry.radius = 0.1;
  far_sphere.X_WG.translation() << -500, 0, 0;  // behind the camera
  std::vector<SceneItem> plain = {far_sphere};
  plain.insert(plain.end(), s.begin(), s.end());
  Renderer r;
  int views = 0;
  for (const double tilt_deg : {-10.0, -35.0, -70.0})
    for (const double yaw_deg : {-20.0, 0.0, 25.0}) {
      Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
      X_WC.linear() = (Eigen::AngleAxisd(deg_to_rad(yaw_deg), Eigen::Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(deg_to_rad(-tilt_deg), Eigen::Vector3d::UnitY())).toRotationMatrix();
      X_WC.translation() << 0, 0, 1.5;
      const CameraView v = CameraView::perspective(X_WC, deg_to_rad(70), 160, 120);
      const Image a = r.render(s, v), b = r.render(plain, v);
      EXPECT_EQ(a.rgb, b.rgb) << "tilt " << tilt_deg << " yaw " << yaw_deg;
      ++views;
    }
  EXPECT_EQ(views, 9);
}

// --- OSMesa is loaded at run time (dlopen), not linked ------------------------------------------

std::string run_error_of(const std::string& library) {
  try {
    check_osmesa_library(library);
  } catch (const RunError& e) {
    return e.what();
  }
  return "";
}

TEST(OsMesaLoading, TheConfiguredLibraryLoads) {
  EXPECT_NE(osmesa_library().find("OSMesa"), std::string::npos) << osmesa_library();
  EXPECT_NO_THROW(check_osmesa_library(osmesa_library()));
}

TEST(OsMesaLoading, AMissingLibraryIsARunErrorNamingIt) {
  const std::string missing = "/nonexistent/fuselab/libOSMesa.so.8";
  const std::string msg = run_error_of(missing);
  EXPECT_NE(msg.find("cannot load"), std::string::npos) << msg;
  EXPECT_NE(msg.find(missing), std::string::npos) << msg;
}

TEST(OsMesaLoading, ALibraryThatIsNotOsMesaIsARunErrorNamingTheMissingFunction) {
  const std::string msg = run_error_of("libc.so.6");  // loads, but has no OSMesa functions
  EXPECT_NE(msg.find("libc.so.6"), std::string::npos) << msg;
  EXPECT_NE(msg.find("OSMesaCreateContextAttribs"), std::string::npos) << msg;
}

// The fuselab binary under the dynamic loader's trace (LD_DEBUG=files lists every library it opens,
// dlopen included): a camera-off drive must not open libOSMesa, a render must.
std::string loader_trace(const std::string& args) {
  const auto log = std::filesystem::temp_directory_path() / ("fuselab_ld_trace_" + std::to_string(::getpid()) + ".txt");
  const std::string cmd = std::string("LD_DEBUG=files '") + FUSELAB_BINARY + "' " + args + " >/dev/null 2>'" + log.string() + "'";
  const int rc = std::system(cmd.c_str());
  std::ifstream f(log);
  std::stringstream ss;
  ss << f.rdbuf();
  std::filesystem::remove(log);
  EXPECT_EQ(rc, 0) << cmd << "\n" << ss.str().substr(0, 2000);
  return ss.str();
}

TEST(OsMesaLoading, ACameraOffRunNeverOpensOsMesaARenderDoes) {
  if (!std::filesystem::exists(FUSELAB_BINARY)) GTEST_SKIP() << "build the fuselab target first: " << FUSELAB_BINARY;
  const std::string src = FUSELAB_SOURCE_DIR;
  const auto out = std::filesystem::temp_directory_path() / "fuselab_osmesa_load_test";
  const std::string drive = loader_trace("drive '" + src + "/worlds/scenario1.sdf' --start 0.5,-3,0 --weights avoid=1,wander=12 --duration 2 --out '" +
                                         out.string() + "' --force");
  EXPECT_NE(drive.find("libc.so"), std::string::npos) << "LD_DEBUG gave no trace";
  EXPECT_EQ(drive.find("OSMesa"), std::string::npos);
  EXPECT_EQ(drive.find("libLLVM"), std::string::npos);
  const std::string render = loader_trace("render '" + src + "/worlds/scenario1.sdf' --pose 0.5,-3,0 --out '" + out.string() + ".png'");
  EXPECT_NE(render.find("libOSMesa"), std::string::npos);
  std::filesystem::remove_all(out);
  std::filesystem::remove(out.string() + ".png");
}

}  // namespace
}  // namespace fuselab
