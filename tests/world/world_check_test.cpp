// check_world_desc: every invariant of a WorldDesc, one case each, with the message it gives (naming
// the model, link, collision or visual and the field) and the line it takes from line_of.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "core/error.h"
#include "world/sdf_loader.h"
#include "world/world.h"
#include "world/world_check.h"
#include "world/world_codec.h"

namespace {

using namespace fuselab;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// A world with one of everything that is valid: a ground plane, a static wall with a visual, a
// beacon with a fiducial, a dynamic ball, a static mesh crate.
WorldDesc valid_world() {
  WorldDesc w;
  w.name = "w";
  w.file = "w.sdf";
  ModelDesc ground;
  ground.name = "ground";
  ground.source_line = 3;
  LinkDesc gl;
  gl.name = "l";
  CollisionDesc gc;
  gc.name = "c";
  gc.geometry.type = GeometryType::kPlane;
  gl.collisions.push_back(gc);
  ground.links.push_back(gl);
  w.models.push_back(ground);

  ModelDesc wall;
  wall.name = "wall";
  wall.source_line = 10;
  wall.X_WM.translation() << 2, -1, 0.25;
  wall.X_WM.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  LinkDesc wl;
  wl.name = "l";
  CollisionDesc wc;
  wc.name = "c";
  wc.geometry.box_size << 4, 0.1, 0.5;
  wc.laser_retro = 0.5;
  wc.friction = 0.3;
  wl.collisions.push_back(wc);
  VisualDesc wv;
  wv.name = "v";
  wv.geometry.box_size << 4, 0.1, 0.5;
  wv.color = {0.25f, 0.5f, 0.75f, 1.0f};
  wl.visuals.push_back(wv);
  wall.links.push_back(wl);
  w.models.push_back(wall);

  ModelDesc beacon;
  beacon.name = "beacon";
  beacon.source_line = 20;
  beacon.fiducial_id = 7;
  LinkDesc bl;
  bl.name = "l";
  CollisionDesc bc;
  bc.name = "c";
  bc.geometry.type = GeometryType::kCylinder;
  bc.geometry.radius = 0.1;
  bc.geometry.length = 0.6;
  bl.collisions.push_back(bc);
  beacon.links.push_back(bl);
  w.models.push_back(beacon);

  ModelDesc ball;
  ball.name = "ball";
  ball.is_static = false;
  ball.source_line = 30;
  ball.X_WM.translation() << 0, 0, 1;
  LinkDesc ll;
  ll.name = "l";
  ll.mass_kg = 2.5;
  ll.inertia_diag << 0.04, 0.05, 0.06;
  CollisionDesc lc;
  lc.name = "c";
  lc.geometry.type = GeometryType::kSphere;
  lc.geometry.radius = 0.2;
  ll.collisions.push_back(lc);
  ball.links.push_back(ll);
  w.models.push_back(ball);

  ModelDesc crate;
  crate.name = "crate";
  crate.source_line = 40;
  LinkDesc cl;
  cl.name = "l";
  CollisionDesc cc;
  cc.name = "c";
  cc.geometry.type = GeometryType::kMesh;
  cc.geometry.mesh_path = FUSELAB_TEST_DATA_DIR "/worlds/meshes/unit_cube.obj";
  cc.geometry.mesh_scale << 2, 1, 1;
  cl.collisions.push_back(cc);
  crate.links.push_back(cl);
  w.models.push_back(crate);
  return w;
}

CollisionDesc& wall_collision(WorldDesc& w) { return w.models[1].links[0].collisions[0]; }
VisualDesc& wall_visual(WorldDesc& w) { return w.models[1].links[0].visuals[0]; }
LinkDesc& ball_link(WorldDesc& w) { return w.models[3].links[0]; }

struct Case {
  const char* name;
  std::function<void(WorldDesc&)> break_it;
  std::string message;  ///< the whole message
  int line;             ///< the model's source_line (no line_of given)
};

std::vector<Case> cases() {
  const std::string wc = "model 'wall' link 'l' collision 'c': ";
  const std::string wv = "model 'wall' link 'l' visual 'v': ";
  const std::string bl = "model 'ball' link 'l': ";
  std::vector<Case> v;
  // poses
  v.push_back({"model_pose_nan", [](WorldDesc& w) { w.models[1].X_WM.translation().x() = kNaN; }, "model 'wall': pose must be finite", 10});
  v.push_back({"model_pose_far", [](WorldDesc& w) { w.models[1].X_WM.translation().y() = 2e4; },
               "model 'wall': pose must lie within 10000 m of the origin, got 20000", 10});
  v.push_back({"link_pose_sheared", [](WorldDesc& w) { w.models[1].links[0].X_ML.linear()(0, 1) = 0.5; },
               "model 'wall' link 'l': pose must be a rotation (orthonormal, determinant +1)", 10});
  v.push_back({"collision_pose_mirrored", [](WorldDesc& w) { wall_collision(w).X_LC.linear()(2, 2) = -1; },
               wc + "pose must be a rotation (orthonormal, determinant +1)", 10});
  v.push_back({"collision_pose_projective", [](WorldDesc& w) { wall_collision(w).X_LC.matrix()(3, 0) = 1; },
               wc + "pose must be a rigid transform (last row 0 0 0 1)", 10});
  v.push_back({"visual_pose_inf", [](WorldDesc& w) { wall_visual(w).X_LV.linear()(1, 1) = kInf; }, wv + "pose must be finite", 10});
  // geometry
  v.push_back({"box_negative", [](WorldDesc& w) { wall_collision(w).geometry.box_size.y() = -0.1; },
               wc + "box size must be a positive finite number, got -0.1", 10});
  v.push_back({"box_zero", [](WorldDesc& w) { wall_collision(w).geometry.box_size.x() = 0; },
               wc + "box size must be a positive finite number, got 0", 10});
  v.push_back({"box_nan", [](WorldDesc& w) { wall_collision(w).geometry.box_size.z() = kNaN; },
               wc + "box size must be a positive finite number, got nan", 10});
  v.push_back({"box_huge", [](WorldDesc& w) { wall_collision(w).geometry.box_size.x() = 1e300; },
               wc + "box size must be within [1e-06, 10000] m, got 1e+300", 10});
  v.push_back({"box_tiny", [](WorldDesc& w) { wall_collision(w).geometry.box_size.x() = 1e-9; },
               wc + "box size must be within [1e-06, 10000] m, got 1e-09", 10});
  v.push_back({"visual_box_inf", [](WorldDesc& w) { wall_visual(w).geometry.box_size.x() = kInf; },
               wv + "box size must be a positive finite number, got inf", 10});
  v.push_back({"cylinder_radius", [](WorldDesc& w) { w.models[2].links[0].collisions[0].geometry.radius = -1; },
               "model 'beacon' link 'l' collision 'c': cylinder radius must be a positive finite number, got -1", 20});
  v.push_back({"cylinder_length", [](WorldDesc& w) { w.models[2].links[0].collisions[0].geometry.length = kInf; },
               "model 'beacon' link 'l' collision 'c': cylinder length must be a positive finite number, got inf", 20});
  v.push_back({"sphere_radius", [](WorldDesc& w) { ball_link(w).collisions[0].geometry.radius = 0; },
               "model 'ball' link 'l' collision 'c': sphere radius must be a positive finite number, got 0", 30});
  v.push_back({"plane_normal_zero", [](WorldDesc& w) { w.models[0].links[0].collisions[0].geometry.plane_normal.setZero(); },
               "model 'ground' link 'l' collision 'c': plane normal must be a non-zero finite vector", 3});
  v.push_back({"plane_normal_nan", [](WorldDesc& w) { w.models[0].links[0].collisions[0].geometry.plane_normal.x() = kNaN; },
               "model 'ground' link 'l' collision 'c': plane normal must be a non-zero finite vector", 3});
  v.push_back({"plane_normal_not_unit", [](WorldDesc& w) { w.models[0].links[0].collisions[0].geometry.plane_normal << 0, 0, 2; },
               "model 'ground' link 'l' collision 'c': plane normal must be a unit vector, got length 2", 3});
  v.push_back({"plane_size", [](WorldDesc& w) { w.models[0].links[0].collisions[0].geometry.plane_size.y() = -5; },
               "model 'ground' link 'l' collision 'c': plane size must be a positive finite number, got -5", 3});
  v.push_back({"plane_in_dynamic_model",
               [](WorldDesc& w) {
                 Geometry& g = ball_link(w).collisions[0].geometry;
                 g = Geometry{};
                 g.type = GeometryType::kPlane;
               },
               "model 'ball' link 'l' collision 'c': a plane can only be part of a static model", 30});
  v.push_back({"mesh_scale", [](WorldDesc& w) { w.models[4].links[0].collisions[0].geometry.mesh_scale.z() = -1; },
               "model 'crate' link 'l' collision 'c': mesh scale must be a positive finite number, got -1", 40});
  v.push_back({"mesh_scale_huge", [](WorldDesc& w) { w.models[4].links[0].collisions[0].geometry.mesh_scale.z() = 1e7; },
               "model 'crate' link 'l' collision 'c': mesh scale must be within [1e-06, 1e+06], got 1e+07", 40});
  v.push_back({"mesh_path", [](WorldDesc& w) { w.models[4].links[0].collisions[0].geometry.mesh_path.clear(); },
               "model 'crate' link 'l' collision 'c': mesh has no file", 40});
  v.push_back({"geometry_type", [](WorldDesc& w) { wall_collision(w).geometry.type = static_cast<GeometryType>(9); },
               wc + "unknown geometry type 9", 10});
  // surfaces and colours
  v.push_back({"laser_retro_negative", [](WorldDesc& w) { wall_collision(w).laser_retro = -1; },
               wc + "laser_retro must be a finite number >= 0, got -1", 10});
  v.push_back({"laser_retro_nan", [](WorldDesc& w) { wall_collision(w).laser_retro = kNaN; },
               wc + "laser_retro must be a finite number >= 0, got nan", 10});
  v.push_back({"laser_retro_huge", [](WorldDesc& w) { wall_collision(w).laser_retro = 1e10; },
               wc + "laser_retro must be at most 1e+09, got 1e+10", 10});
  v.push_back({"friction_inf", [](WorldDesc& w) { wall_collision(w).friction = kInf; },
               wc + "friction mu must be a finite number >= 0, got inf", 10});
  v.push_back({"color_above_one", [](WorldDesc& w) { wall_visual(w).color[2] = 1.5f; },
               wv + "diffuse colour components must be in [0, 1]", 10});
  v.push_back({"color_nan", [](WorldDesc& w) { wall_visual(w).color[0] = std::numeric_limits<float>::quiet_NaN(); },
               wv + "diffuse colour components must be in [0, 1]", 10});
  // mass and inertia (non-static models only)
  v.push_back({"mass_zero", [](WorldDesc& w) { ball_link(w).mass_kg = 0; }, bl + "a non-static model needs mass > 0, got 0 kg", 30});
  v.push_back({"mass_nan", [](WorldDesc& w) { ball_link(w).mass_kg = kNaN; }, bl + "a non-static model needs mass > 0, got nan kg", 30});
  v.push_back({"mass_huge", [](WorldDesc& w) { ball_link(w).mass_kg = 1e300; },
               bl + "mass must be within [1e-06, 1e+06] kg, got 1e+300 kg", 30});
  v.push_back({"mass_tiny", [](WorldDesc& w) { ball_link(w).mass_kg = 1e-300; },
               bl + "mass must be within [1e-06, 1e+06] kg, got 1e-300 kg", 30});
  v.push_back({"inertia_negative", [](WorldDesc& w) { ball_link(w).inertia_diag.y() = -0.01; },
               bl + "inertia must be finite and positive semi-definite", 30});
  v.push_back({"inertia_inf", [](WorldDesc& w) { ball_link(w).inertia_diag.x() = kInf; },
               bl + "inertia must be finite and positive semi-definite", 30});
  v.push_back({"inertia_huge", [](WorldDesc& w) { ball_link(w).inertia_diag.z() = 1e20; },
               bl + "inertia must be at most 1e+15 kg m², got 1e+20", 30});
  v.push_back({"inertial_pose", [](WorldDesc& w) { ball_link(w).X_LI.translation().z() = kNaN; }, bl + "inertial pose must be finite", 30});
  // fiducials
  v.push_back({"fiducial_64", [](WorldDesc& w) { w.models[2].fiducial_id = 64; }, "model 'beacon': fiducial id 64 is outside 0..63", 20});
  v.push_back({"fiducial_negative", [](WorldDesc& w) { w.models[2].fiducial_id = -1; }, "model 'beacon': fiducial id -1 is outside 0..63", 20});
  v.push_back({"fiducial_twice", [](WorldDesc& w) { w.models[4].fiducial_id = 7; },
               "fiducial id 7 of model 'crate' is already used by model 'beacon'", 40});
  return v;
}

TEST(CheckWorldDesc, AValidWorldPasses) {
  EXPECT_NO_THROW(check_world_desc(valid_world()));
  EXPECT_NO_THROW(check_world_desc(WorldDesc{}));
}

TEST(CheckWorldDesc, TheValuesAStaticModelDoesNotUseAreNotChecked) {
  WorldDesc w = valid_world();
  w.models[1].links[0].mass_kg = kNaN;  // static: World never reads it
  w.models[1].links[0].X_LI.translation().x() = kNaN;
  EXPECT_NO_THROW(check_world_desc(w));
}

TEST(CheckWorldDesc, EachBrokenInvariantGivesItsMessage) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    WorldDesc w = valid_world();
    c.break_it(w);
    try {
      check_world_desc(w);
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_EQ(e.message(), c.message);
      EXPECT_EQ(e.file(), "w.sdf");
      EXPECT_EQ(e.line(), c.line);
    }
  }
}

TEST(CheckWorldDesc, TheLineComesFromLineOfWithThePlace) {
  WorldDesc w = valid_world();
  ball_link(w).collisions[0].geometry.radius = -2;
  std::vector<DescPlace> asked;
  try {
    check_world_desc(w, [&](const DescPlace& p) {
      asked.push_back(p);
      return 77;
    });
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 77);
    EXPECT_EQ(std::string(e.what()), "w.sdf:77: model 'ball' link 'l' collision 'c': sphere radius must be a positive finite number, got -2");
  }
  ASSERT_EQ(asked.size(), 1u);
  EXPECT_EQ(asked[0].part, DescPlace::Part::kCollision);
  EXPECT_EQ(asked[0].model, 3);
  EXPECT_EQ(asked[0].link, 0);
  EXPECT_EQ(asked[0].index, 0);
  EXPECT_EQ(asked[0].field, DescPlace::Field::kSphereRadius);
}

TEST(CheckWorldDesc, TheFirstBrokenValueInModelOrderIsReported) {
  WorldDesc w = valid_world();
  w.models[4].links[0].collisions[0].geometry.mesh_scale.x() = 0;
  wall_collision(w).friction = -3;
  try {
    check_world_desc(w);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.message(), "model 'wall' link 'l' collision 'c': friction mu must be a finite number >= 0, got -3");
  }
}

TEST(CheckWorldDesc, AWorldThatPassesBuildsAndSteps) {
  World world(valid_world());
  for (int i = 0; i < 5; ++i) world.step(0.02);
  for (const WorldBody& b : world.bodies()) EXPECT_TRUE(std::isfinite(b.object->getWorldTransform().getOrigin().z()));
}

TEST(CheckWorldDesc, TheShippedWorldsPass) {
  for (const char* name : {"scenario1", "scenario2", "scenario3", "arena100"}) {
    SCOPED_TRACE(name);
    EXPECT_NO_THROW(check_world_desc(load_sdf_world(FUSELAB_SOURCE_DIR "/worlds/" + std::string(name) + ".sdf")));
  }
}

TEST(CheckWorldDesc, TheCodecRefusesADescThatFailsTheCheck) {
  WorldDesc w = valid_world();
  wall_collision(w).geometry.box_size.x() = -1;
  const std::string bytes = encode_world(w);
  try {
    decode_world(bytes);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.message(), "model 'wall' link 'l' collision 'c': box size must be a positive finite number, got -1");
    EXPECT_EQ(e.line(), 10);  // the model's source_line travels with the bytes
  }
  EXPECT_NO_THROW(decode_world(encode_world(valid_world())));
}

}  // namespace
