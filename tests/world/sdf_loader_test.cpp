// SDF world loading: every feature read with its exact numbers, and bad input rejected with the
// right line and message.
#include "world/sdf_loader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "core/error.h"
#include "core/files.h"
#include "support/expect_input_error.h"

namespace fuselab {
namespace {

const std::string kData = FUSELAB_TEST_DATA_DIR "/worlds";

const ModelDesc& model(const WorldDesc& w, const std::string& name) {
  for (const auto& m : w.models)
    if (m.name == name) return m;
  throw std::runtime_error("no model " + name);
}

/// 1-based line of the first occurrence of `marker` in `text` (computed independently of the loader).
int line_of(const std::string& text, const std::string& marker) {
  const auto pos = text.find(marker);
  if (pos == std::string::npos) return -1;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
}

TEST(SdfLoader, ReadsEveryFeatureWithExactNumbers) {
  const std::string path = kData + "/features.sdf";
  const std::string text = read_file(path);
  const WorldDesc w = load_sdf_world(path);
  EXPECT_EQ(w.name, "features");
  EXPECT_EQ(w.file, path);
  ASSERT_EQ(w.models.size(), 5u);

  // Ground plane.
  const ModelDesc& ground = model(w, "ground_plane");
  EXPECT_TRUE(ground.is_ground());
  EXPECT_EQ(ground.links.at(0).collisions.at(0).geometry.type, GeometryType::kPlane);
  EXPECT_EQ(ground.links[0].collisions[0].geometry.plane_size, Eigen::Vector2d(50, 50));

  // Wall: model yawed by 90°, link offset 0.5 m along the model's x, collision offset 0.25 m along
  // the link's y. In the world the collision centre is at (2, -1, 0.25) + Rz(90°)(0.5, 0.25, 0)
  // = (2 - 0.25, -1 + 0.5, 0.25).
  const ModelDesc& wall = model(w, "wall");
  EXPECT_TRUE(wall.is_static);
  EXPECT_FALSE(wall.fiducial_id.has_value());
  EXPECT_EQ(wall.source_line, line_of(text, "<model name=\"wall\">"));
  ASSERT_EQ(wall.links.size(), 1u);
  const LinkDesc& wl = wall.links[0];
  ASSERT_EQ(wl.collisions.size(), 1u);
  const CollisionDesc& wc = wl.collisions[0];
  EXPECT_EQ(wc.geometry.type, GeometryType::kBox);
  EXPECT_EQ(wc.geometry.box_size, Eigen::Vector3d(4, 0.1, 0.5));
  EXPECT_EQ(wc.laser_retro, 0.5);
  EXPECT_EQ(wc.friction, 0.3);
  const Eigen::Vector3d p_WC = (wall.X_WM * wl.X_ML * wc.X_LC).translation();
  EXPECT_NEAR(p_WC.x(), 1.75, 1e-12);
  EXPECT_NEAR(p_WC.y(), -0.5, 1e-12);
  EXPECT_NEAR(p_WC.z(), 0.25, 1e-12);
  ASSERT_EQ(wl.visuals.size(), 1u);
  EXPECT_EQ(wl.visuals[0].color, (Rgba{0.25f, 0.5f, 0.75f, 1.0f}));

  // Fiducial beacon.
  const ModelDesc& beacon = model(w, "beacon");
  ASSERT_TRUE(beacon.fiducial_id.has_value());
  EXPECT_EQ(*beacon.fiducial_id, 7);
  EXPECT_EQ(w.find_fiducial(7), 2);
  EXPECT_EQ(w.find_fiducial(1), -1);
  const Geometry& bg = beacon.links[0].collisions[0].geometry;
  EXPECT_EQ(bg.type, GeometryType::kCylinder);
  EXPECT_EQ(bg.radius, 0.1);
  EXPECT_EQ(bg.length, 0.6);
  EXPECT_EQ(beacon.links[0].collisions[0].laser_retro, 1.0);
  EXPECT_EQ(beacon.links[0].collisions[0].friction, 0.8);  // WorldDesc default when <surface> is absent

  // Dynamic ball with its inertial.
  const ModelDesc& ball = model(w, "ball");
  EXPECT_FALSE(ball.is_static);
  const LinkDesc& bl = ball.links[0];
  EXPECT_EQ(bl.mass_kg, 2.5);
  EXPECT_EQ(bl.inertia_diag, Eigen::Vector3d(0.04, 0.05, 0.06));
  EXPECT_NEAR(bl.X_LI.translation().z(), 0.01, 1e-15);
  EXPECT_NEAR((bl.X_LI.linear() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  EXPECT_EQ(bl.collisions[0].geometry.radius, 0.2);

  // Mesh resolved relative to the SDF file's folder.
  const Geometry& mg = model(w, "crate").links[0].collisions[0].geometry;
  EXPECT_EQ(mg.type, GeometryType::kMesh);
  EXPECT_EQ(std::filesystem::path(mg.mesh_path),
            std::filesystem::absolute(kData + "/meshes/unit_cube.obj").lexically_normal());
  EXPECT_EQ(mg.mesh_scale, Eigen::Vector3d(2, 1, 1));
}

TEST(SdfLoader, BoundsAreTheModelsBoxGrownByFiveMetres) {
  const WorldDesc w = load_sdf_world(kData + "/features.sdf");
  // Extremes, ground aside: wall box (yawed 90°: 0.1 along x, 4 along y) centred at (1.75, -0.5):
  // x to 1.8, y from -2.5; beacon r 0.1 at (-3, 4): x from -3.1, y to 4.1. The ball and the crate
  // lie inside those in x and y (z is left out: WorldDesc bounds a mesh by its scale only).
  const Aabb b = w.bounds();
  EXPECT_NEAR(b.min.x(), -3.1 - 5, 1e-12);
  EXPECT_NEAR(b.max.x(), 1.8 + 5, 1e-12);
  EXPECT_NEAR(b.min.y(), -2.5 - 5, 1e-12);
  EXPECT_NEAR(b.max.y(), 4.1 + 5, 1e-12);
  const Aabb b0 = w.bounds(0.0);
  EXPECT_NEAR(b0.max.x(), 1.8, 1e-12);
}

TEST(SdfLoader, MissingFileIsAnInputError) {
  EXPECT_INPUT_ERROR(load_sdf_world(kData + "/no_such_world.sdf"), kData + "/no_such_world.sdf", 0, "cannot read");
}

TEST(SdfLoader, TruncatedFileIsAnInputErrorWithALine) {
  const std::string path = kData + "/truncated.sdf";
  // The file stops inside line 20 (`<laser_retro>0.5</l`).
  EXPECT_INPUT_ERROR(load_sdf_world(path), path, 20, "malformed XML");
}

struct BadCase {
  const char* name;
  std::string sdf;
  std::string line_marker;  ///< the error's line is the first line holding this text
  const char* message;      ///< a part of the expected message
};

std::string world_with(const std::string& models) {
  return "<?xml version=\"1.0\"?>\n<sdf version=\"1.9\" xmlns:fuselab=\"urn:fuselab\">\n  <world name=\"t\">\n" + models +
         "  </world>\n</sdf>\n";
}

std::string static_box(const std::string& size) {
  return "    <model name=\"b\">\n      <static>true</static>\n      <link name=\"l\">\n        <collision name=\"c\">\n"
         "          <geometry><box><size>" + size + "</size></box></geometry>\n        </collision>\n      </link>\n    </model>\n";
}

std::string static_geometry(const std::string& geometry) {
  return "    <model name=\"g\">\n      <static>true</static>\n      <link name=\"l\">\n        <collision name=\"c\">\n"
         "          <geometry>\n            " + geometry + "\n          </geometry>\n        </collision>\n      </link>\n    </model>\n";
}

std::string fiducial_model(const std::string& name, const std::string& id) {
  return "    <model name=\"" + name + "\">\n      <static>true</static>\n      <fuselab:fiducial id=\"" + id +
         "\"/>\n      <link name=\"l\">\n        <collision name=\"c\">\n"
         "          <geometry><cylinder><radius>0.1</radius><length>0.6</length></cylinder></geometry>\n"
         "        </collision>\n      </link>\n    </model>\n";
}

std::vector<BadCase> bad_cases() {
  std::vector<BadCase> v;
  v.push_back({"malformed_xml",
               "<?xml version=\"1.0\"?>\n<sdf version=\"1.9\">\n  <world name=\"t\">\n    <model name=\"m\">\n"
               "      <static>true<static>\n    </model>\n  </world>\n</sdf>\n",
               "<static>true<static>", "malformed XML"});
  {
    // Cut inside an element: the error is on the line where the text stops.
    const std::string cut = world_with(static_box("1 1 1")).substr(0, 150);
    v.push_back({"truncated_text", cut, cut.substr(cut.size() - 6), "malformed XML"});
  }
  v.push_back({"negative_box_size", world_with(static_box("1 -2 1")), "<size>", "box size must be a positive finite number"});
  v.push_back({"zero_box_size", world_with(static_box("0 1 1")), "<size>", "box size must be a positive finite number"});
  v.push_back({"non_numeric_size", world_with(static_box("1 abc 1")), "<size>", "Unable to set value [1 abc 1"});
  v.push_back({"zero_cylinder_radius",
               world_with(static_geometry("<cylinder>\n<radius>0</radius><length>1</length></cylinder>")), "<radius>",
               "cylinder radius must be a positive finite number"});
  v.push_back({"negative_sphere_radius", world_with(static_geometry("<sphere>\n<radius>-0.5</radius></sphere>")),
               "<radius>", "sphere radius must be a positive finite number"});
  v.push_back({"fiducial_id_64", world_with(fiducial_model("f", "64")), "<fuselab:fiducial", "fiducial id 64 is outside 0..63"});
  v.push_back({"fiducial_id_negative", world_with(fiducial_model("f", "-1")), "<fuselab:fiducial", "outside 0..63"});
  v.push_back({"fiducial_id_text", world_with(fiducial_model("f", "seven")), "<fuselab:fiducial", "is not an integer"});
  {
    std::string g = fiducial_model("g", "3");
    g.replace(g.find("id=\"3\""), 6, "id='3'");  // so the second one's line can be found
    v.push_back({"fiducial_id_twice", world_with(fiducial_model("f", "3") + g), "id='3'", "already used by model 'f'"});
  }
  v.push_back({"heightmap", world_with(static_geometry("<heightmap><uri>h.png</uri></heightmap>")), "<heightmap>",
               "unsupported geometry <heightmap>"});
  v.push_back({"polyline", world_with(static_geometry("<polyline><point>0 0</point><point>1 0</point><point>1 1</point><height>1</height></polyline>")),
               "<polyline>", "unsupported geometry <polyline>"});
  v.push_back({"capsule", world_with(static_geometry("<capsule><radius>0.1</radius><length>1</length></capsule>")),
               "<capsule>", "unsupported geometry <capsule>"});
  v.push_back({"missing_mesh", world_with(static_geometry("<mesh>\n<uri>meshes/does_not_exist.stl</uri></mesh>")),
               "<uri>", "mesh file not found: meshes/does_not_exist.stl"});
  v.push_back({"missing_model_mesh", world_with(static_geometry("<mesh>\n<uri>model://nowhere/x.dae</uri></mesh>")),
               "<uri>", "mesh file not found: model://nowhere/x.dae"});
  v.push_back({"non_static_zero_mass",
               world_with("    <model name=\"d\">\n      <link name=\"l\">\n        <inertial>\n          <mass>0</mass>\n"
                          "        </inertial>\n        <collision name=\"c\">\n"
                          "          <geometry><sphere><radius>0.1</radius></sphere></geometry>\n"
                          "        </collision>\n      </link>\n    </model>\n"),
               "<mass>", "a non-static model needs mass > 0"});
  v.push_back({"negative_laser_retro",
               world_with("    <model name=\"r\">\n      <static>true</static>\n      <link name=\"l\">\n        <collision name=\"c\">\n"
                          "          <laser_retro>-1</laser_retro>\n"
                          "          <geometry><sphere><radius>0.1</radius></sphere></geometry>\n"
                          "        </collision>\n      </link>\n    </model>\n"),
               "<laser_retro>", "laser_retro must be a finite number >= 0"});
  v.push_back({"misspelt_element",
               world_with("    <model name=\"r\">\n      <static>true</static>\n      <link name=\"l\">\n        <collision name=\"c\">\n"
                          "          <laser_retr>1</laser_retr>\n"
                          "          <geometry><sphere><radius>0.1</radius></sphere></geometry>\n"
                          "        </collision>\n      </link>\n    </model>\n"),
               "<laser_retr>", "unknown element <laser_retr> in <collision>"});
  // A pose beyond check_world_desc's 1e4 m (accepted before it); a normal whose length overflows, which
  // libsdformat normalises to zero.
  v.push_back({"far_pose",
               world_with("    <model name=\"p\">\n      <static>true</static>\n      <pose>20000 0 0 0 0 0</pose>\n"
                          "      <link name=\"l\">\n        <collision name=\"c\">\n"
                          "          <geometry><sphere><radius>0.1</radius></sphere></geometry>\n"
                          "        </collision>\n      </link>\n    </model>\n"),
               "<pose>", "model 'p': pose must lie within 10000 m of the origin, got 20000"});
  v.push_back({"plane_normal_overflows",
               world_with(static_geometry("<plane>\n<normal>1e300 1e300 0</normal><size>10 10</size></plane>")), "<normal>",
               "plane normal must be a non-zero finite vector"});
  v.push_back({"no_geometry",
               world_with("    <model name=\"r\">\n      <static>true</static>\n      <link name=\"l\">\n        <collision name=\"c\">\n"
                          "        </collision>\n      </link>\n    </model>\n"),
               "<collision", "no geometry"});
  return v;
}

TEST(SdfLoader, BadInputThrowsInputErrorAtTheRightLine) {
  for (const BadCase& c : bad_cases()) {
    SCOPED_TRACE(c.name);
    const std::string file = kData + "/" + c.name + ".sdf";  // names the text; never read
    const int want_line = line_of(c.sdf, c.line_marker);
    ASSERT_GT(want_line, 0) << "marker not in the case's text";
    try {
      parse_sdf_world(c.sdf, file);
      ADD_FAILURE() << "no error for " << c.name;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), file);
      EXPECT_EQ(e.line(), want_line) << e.what();
      EXPECT_NE(e.message().find(c.message), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()), file + ":" + std::to_string(want_line) + ": " + e.message());
      EXPECT_EQ(e.message().find('\n'), std::string::npos) << "one line: " << e.what();
    }
  }
}

TEST(SdfLoader, LibraryPrintsNothingOnBadInput) {
  const auto cases = bad_cases();
  testing::internal::CaptureStderr();
  testing::internal::CaptureStdout();
  for (const BadCase& c : cases) {
    try {
      parse_sdf_world(c.sdf, "quiet.sdf");
    } catch (const InputError&) {
    }
  }
  const std::string out = testing::internal::GetCapturedStdout();
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(out, "");
  EXPECT_EQ(err, "");
}

TEST(SdfLoader, ModelUriMeshesAreFoundThroughTheResourcePath) {
  // model://NAME/... resolves under each FUSELAB_RESOURCE_PATH folder; the test data folder holds meshes/.
  const std::string text =
      world_with(static_geometry("<mesh><uri>model://meshes/unit_cube.obj</uri></mesh>"));
  const char* old = std::getenv("FUSELAB_RESOURCE_PATH");
  const std::string saved = old ? old : "";
  setenv("FUSELAB_RESOURCE_PATH", ("/nonexistent:" + kData).c_str(), 1);
  WorldDesc w;
  EXPECT_NO_THROW(w = parse_sdf_world(text, "/elsewhere/inline.sdf"));
  if (old) setenv("FUSELAB_RESOURCE_PATH", saved.c_str(), 1);
  else unsetenv("FUSELAB_RESOURCE_PATH");
  ASSERT_EQ(w.models.size(), 1u);
  EXPECT_EQ(std::filesystem::path(w.models[0].links[0].collisions[0].geometry.mesh_path),
            std::filesystem::absolute(kData + "/meshes/unit_cube.obj").lexically_normal());
}

}  // namespace
}  // namespace fuselab
