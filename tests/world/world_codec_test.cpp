// WorldDesc to bytes and back: every field comes back with the same bits, and bytes that are cut
// short, too long or corrupt are refused.
#include "world/world_codec.h"

#include <gtest/gtest.h>

#include <cstring>
#include <stdexcept>
#include <string>

#include "world/sdf_loader.h"

namespace fuselab {
namespace {

const std::string kData = FUSELAB_TEST_DATA_DIR "/worlds";

// Bitwise equality of doubles (0.1 and the decimal text "0.1" are not the question here).
template <typename M>
bool same_bits(const M& a, const M& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_same(const Geometry& a, const Geometry& b) {
  EXPECT_EQ(a.type, b.type);
  EXPECT_TRUE(same_bits(a.box_size, b.box_size));
  EXPECT_TRUE(same_bits(a.radius, b.radius));
  EXPECT_TRUE(same_bits(a.length, b.length));
  EXPECT_TRUE(same_bits(a.plane_normal, b.plane_normal));
  EXPECT_TRUE(same_bits(a.plane_size, b.plane_size));
  EXPECT_EQ(a.mesh_path, b.mesh_path);
  EXPECT_TRUE(same_bits(a.mesh_scale, b.mesh_scale));
}

void expect_same(const WorldDesc& a, const WorldDesc& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.file, b.file);
  ASSERT_EQ(a.models.size(), b.models.size());
  for (std::size_t i = 0; i < a.models.size(); ++i) {
    const ModelDesc &ma = a.models[i], &mb = b.models[i];
    EXPECT_EQ(ma.name, mb.name);
    EXPECT_EQ(ma.is_static, mb.is_static);
    EXPECT_TRUE(same_bits(ma.X_WM.matrix(), mb.X_WM.matrix()));
    EXPECT_EQ(ma.fiducial_id, mb.fiducial_id);
    EXPECT_EQ(ma.source_line, mb.source_line);
    ASSERT_EQ(ma.links.size(), mb.links.size());
    for (std::size_t j = 0; j < ma.links.size(); ++j) {
      const LinkDesc &la = ma.links[j], &lb = mb.links[j];
      EXPECT_EQ(la.name, lb.name);
      EXPECT_TRUE(same_bits(la.X_ML.matrix(), lb.X_ML.matrix()));
      EXPECT_TRUE(same_bits(la.mass_kg, lb.mass_kg));
      EXPECT_TRUE(same_bits(la.inertia_diag, lb.inertia_diag));
      EXPECT_TRUE(same_bits(la.X_LI.matrix(), lb.X_LI.matrix()));
      ASSERT_EQ(la.collisions.size(), lb.collisions.size());
      for (std::size_t k = 0; k < la.collisions.size(); ++k) {
        EXPECT_EQ(la.collisions[k].name, lb.collisions[k].name);
        EXPECT_TRUE(same_bits(la.collisions[k].X_LC.matrix(), lb.collisions[k].X_LC.matrix()));
        expect_same(la.collisions[k].geometry, lb.collisions[k].geometry);
        EXPECT_TRUE(same_bits(la.collisions[k].laser_retro, lb.collisions[k].laser_retro));
        EXPECT_TRUE(same_bits(la.collisions[k].friction, lb.collisions[k].friction));
      }
      ASSERT_EQ(la.visuals.size(), lb.visuals.size());
      for (std::size_t k = 0; k < la.visuals.size(); ++k) {
        EXPECT_EQ(la.visuals[k].name, lb.visuals[k].name);
        EXPECT_TRUE(same_bits(la.visuals[k].X_LV.matrix(), lb.visuals[k].X_LV.matrix()));
        expect_same(la.visuals[k].geometry, lb.visuals[k].geometry);
        EXPECT_EQ(la.visuals[k].color, lb.visuals[k].color);
      }
    }
  }
}

TEST(WorldCodec, ALoadedWorldComesBackWithTheSameBits) {
  // features.sdf has every geometry type, a mesh, a fiducial, a dynamic model and colours
  const WorldDesc w = load_sdf_world(kData + "/features.sdf");
  bool has_fiducial = false, has_mesh = false, has_dynamic = false;
  for (const auto& m : w.models) {
    has_fiducial |= m.fiducial_id.has_value();
    has_dynamic |= !m.is_static;
    for (const auto& l : m.links) {
      for (const auto& c : l.collisions) has_mesh |= c.geometry.type == GeometryType::kMesh;
      for (const auto& v : l.visuals) has_mesh |= v.geometry.type == GeometryType::kMesh;
    }
  }
  ASSERT_TRUE(has_fiducial && has_mesh && has_dynamic) << "the fixture no longer covers every field";
  const std::string bytes = encode_world(w);
  const WorldDesc back = decode_world(bytes);
  expect_same(w, back);
  EXPECT_EQ(encode_world(back), bytes);
}

TEST(WorldCodec, AHandMadeWorldWithEveryFieldSet) {
  WorldDesc w;
  w.name = "hand";
  w.file = "";
  ModelDesc m;
  m.name = "m";
  m.is_static = false;
  m.X_WM.translation() << 0.1, -2.0 / 3.0, 1e-300;
  m.X_WM.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  m.fiducial_id = 0;  // present and zero is not absent
  m.source_line = 17;
  LinkDesc l;
  l.mass_kg = 25.0;
  l.inertia_diag << 1, 2, 3;
  CollisionDesc c;
  c.geometry.type = GeometryType::kCylinder;
  c.geometry.radius = 0.05;
  c.geometry.length = 0.3;
  c.laser_retro = 2000;
  c.friction = 0.25;
  l.collisions.push_back(c);
  VisualDesc v;
  v.geometry.type = GeometryType::kMesh;
  v.geometry.mesh_path = "/a/b c.obj";
  v.geometry.mesh_scale << 0.001, 0.001, 0.001;
  v.color = {0.1f, 0.2f, 0.3f, 0.5f};
  l.visuals.push_back(v);
  m.links.push_back(l);
  w.models.push_back(m);
  w.models.push_back(ModelDesc{});  // defaults, no fiducial
  const WorldDesc back = decode_world(encode_world(w));
  expect_same(w, back);
  EXPECT_EQ(back.models[0].fiducial_id, std::optional<int>(0));
  EXPECT_FALSE(back.models[1].fiducial_id.has_value());
}

TEST(WorldCodec, RefusesBytesCutShortOrWithBytesLeftOver) {
  const std::string bytes = encode_world(load_sdf_world(kData + "/features.sdf"));
  for (std::size_t n : {std::size_t{0}, std::size_t{3}, bytes.size() / 2, bytes.size() - 1})
    EXPECT_THROW(decode_world(bytes.substr(0, n)), std::runtime_error) << n << " of " << bytes.size() << " bytes";
  EXPECT_THROW(decode_world(bytes + "x"), std::runtime_error);
}

TEST(WorldCodec, RefusesAnUnknownGeometryTypeAndAHugeCount) {
  WorldDesc w;
  ModelDesc m;
  LinkDesc l;
  l.collisions.emplace_back();
  m.links.push_back(l);
  w.models.push_back(m);
  std::string bytes = encode_world(w);
  // the collision's geometry type is the 4 bytes after its name and pose: find it by encoding a
  // second world that differs only there
  w.models[0].links[0].collisions[0].geometry.type = GeometryType::kSphere;
  const std::string other = encode_world(w);
  ASSERT_EQ(bytes.size(), other.size());
  std::size_t at = 0;
  while (at < bytes.size() && bytes[at] == other[at]) ++at;
  ASSERT_LT(at, bytes.size());
  bytes[at] = 99;
  EXPECT_THROW(decode_world(bytes), std::runtime_error);
  // a model count far beyond what the bytes could hold is refused before anything is allocated
  std::string huge = encode_world(WorldDesc{});
  const std::uint64_t n = ~std::uint64_t{0} >> 4;
  std::memcpy(&huge[huge.size() - sizeof n], &n, sizeof n);
  EXPECT_THROW(decode_world(huge), std::runtime_error);
}

}  // namespace
}  // namespace fuselab
