#pragma once
/// \file The byte format of the world_desc fuzz harness: a small decoder that turns any bytes into a
/// WorldDesc (counts, geometry types, sizes, poses, surfaces, fiducial ids; NaN, infinities, negative
/// and huge numbers all reachable in one byte), and the encoder that writes a WorldDesc in it, which
/// makes the seed corpus (tests/fuzz/corpus/world_desc/) from the shipped worlds. Header only: the
/// harness (fuzz preset) and the world tests (release preset) both include it.
///
/// Bytes past the end read as 0, so every input decodes; a model, collision or visual that would
/// start past the end is not made (a count of 255 in the last byte gives no 255 empty models). Layout (u8 = one byte, num = a number):
///   world:     u8 models, then each model
///   model:     u8 flags (bit 0 static, bit 1 fiducial), [i8 fiducial id], pose, u8 links (% 4), links
///   link:      pose, [non-static: num mass, 3 num inertia, pose inertial], u8 collisions,
///              collisions, u8 visuals, visuals
///   collision: pose, geometry, num laser_retro, num friction
///   visual:    pose, geometry, u8 has colour, [4 num colour]
///   geometry:  u8 type (% 6: box, cylinder, sphere, plane, mesh, an unknown type), then
///              box 3 num; cylinder num radius, num length; sphere num radius;
///              plane 3 num normal, 2 num size; mesh u8 file (% 4, kMeshFiles), 3 num scale
///   pose:      u8 mode (% 3): 0 identity; 1 3 num translation, 3 num roll pitch yaw (rad);
///              2 12 num: the rotation matrix row by row, then the translation (any matrix)
///   num:       u8 tag: 0 the next 8 bytes as a double; 1 NaN; 2 +inf; 3 -inf; 4 0; 5 -0; 6 1e300;
///              7 -1e300; 8 the smallest denormal; 9 1e4; 10 1e-6; 11 1; 12..127 an i16 q, value q/1000;
///              128..255 an i16 q, value q
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>

#include "world/world_desc.h"

namespace fuselab::fuzz {

/// Mesh files a decoded mesh may name, relative to the source folder; the last does not exist.
inline const char* const kMeshFiles[4] = {"tests/data/worlds/meshes/unit_cube.obj", "models/pioneer3dx/meshes/wheel.obj",
                                          "models/pioneer3dx/meshes/chassis.obj", "tests/data/worlds/meshes/no_such_mesh.obj"};

class DescBytesReader {
 public:
  DescBytesReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  std::uint8_t u8() { return at_ < size_ ? data_[at_++] : 0; }
  bool at_end() const { return at_ >= size_; }
  std::int16_t i16() {
    const std::uint16_t lo = u8(), hi = u8();
    return static_cast<std::int16_t>(static_cast<std::uint16_t>(lo | (hi << 8)));
  }
  double num() {
    const std::uint8_t tag = u8();
    switch (tag) {
      case 0: {
        std::uint8_t b[8];
        for (auto& x : b) x = u8();
        double v;
        std::memcpy(&v, b, sizeof v);
        return v;
      }
      case 1: return std::numeric_limits<double>::quiet_NaN();
      case 2: return std::numeric_limits<double>::infinity();
      case 3: return -std::numeric_limits<double>::infinity();
      case 4: return 0.0;
      case 5: return -0.0;
      case 6: return 1e300;
      case 7: return -1e300;
      case 8: return std::numeric_limits<double>::denorm_min();
      case 9: return 1e4;
      case 10: return 1e-6;
      case 11: return 1.0;
      default: {
        const double q = i16();
        return tag < 128 ? q / 1000.0 : q;
      }
    }
  }
  Eigen::Isometry3d pose() {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    switch (u8() % 3) {
      case 0: break;
      case 1: {
        const double x = num(), y = num(), z = num(), roll = num(), pitch = num(), yaw = num();
        X.translation() << x, y, z;
        X.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                      Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                         .toRotationMatrix();
        break;
      }
      default:
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) X.linear()(r, c) = num();
        for (int i = 0; i < 3; ++i) X.translation()[i] = num();
    }
    return X;
  }
  Geometry geometry(const std::string& source_dir) {
    Geometry g;
    const int type = u8() % 6;
    g.type = static_cast<GeometryType>(type);
    switch (type) {
      case 0: g.box_size << num(), num(), num(); break;
      case 1: g.radius = num(); g.length = num(); break;
      case 2: g.radius = num(); break;
      case 3:
        g.plane_normal << num(), num(), num();
        g.plane_size << num(), num();
        break;
      case 4:
        g.mesh_path = source_dir + "/" + kMeshFiles[u8() % 4];
        g.mesh_scale << num(), num(), num();
        break;
      default: break;  // an unknown type: check_world_desc must refuse it
    }
    return g;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

/// The WorldDesc that `data` describes (never throws; the values may be anything).
inline WorldDesc decode_desc_bytes(const std::uint8_t* data, std::size_t size, const std::string& source_dir) {
  DescBytesReader r(data, size);
  WorldDesc w;
  w.name = "fuzz";
  const int models = r.u8();
  for (int mi = 0; mi < models && !r.at_end(); ++mi) {
    ModelDesc m;
    m.name = "m" + std::to_string(mi);
    const std::uint8_t flags = r.u8();
    m.is_static = flags & 1;
    if (flags & 2) m.fiducial_id = static_cast<std::int8_t>(r.u8());
    m.X_WM = r.pose();
    const int links = r.u8() % 4;
    for (int li = 0; li < links; ++li) {
      LinkDesc l;
      l.name = "l" + std::to_string(li);
      l.X_ML = r.pose();
      if (!m.is_static) {
        l.mass_kg = r.num();
        l.inertia_diag << r.num(), r.num(), r.num();
        l.X_LI = r.pose();
      }
      const int collisions = r.u8();
      for (int ci = 0; ci < collisions && !r.at_end(); ++ci) {
        CollisionDesc c;
        c.name = "c" + std::to_string(ci);
        c.X_LC = r.pose();
        c.geometry = r.geometry(source_dir);
        c.laser_retro = r.num();
        c.friction = r.num();
        l.collisions.push_back(std::move(c));
      }
      const int visuals = r.u8();
      for (int vi = 0; vi < visuals && !r.at_end(); ++vi) {
        VisualDesc v;
        v.name = "v" + std::to_string(vi);
        v.X_LV = r.pose();
        v.geometry = r.geometry(source_dir);
        if (r.u8() & 1)
          for (float& k : v.color) k = static_cast<float>(r.num());
        l.visuals.push_back(std::move(v));
      }
      m.links.push_back(std::move(l));
    }
    w.models.push_back(std::move(m));
  }
  return w;
}

/// Writes a WorldDesc in the format decode_desc_bytes reads. Names and source lines are not kept;
/// counts beyond the format's limits, and mesh files not in kMeshFiles (they become the missing one),
/// are the caller's to avoid. Numbers that are a whole number of thousandths below 32.768 take
/// three bytes, others nine (their exact bits); rotations go as roll, pitch, yaw.
class DescBytesWriter {
 public:
  explicit DescBytesWriter(std::string source_dir) : source_dir_(std::move(source_dir)) {}

  void u8(unsigned v) { out_.push_back(static_cast<char>(v & 0xff)); }
  void num(double v) {
    const double milli = std::round(v * 1000.0);
    if (std::isfinite(v) && std::abs(milli) <= 32767 && milli / 1000.0 == v && !(v == 0.0 && std::signbit(v))) {
      u8(12);
      i16(static_cast<std::int16_t>(milli));
      return;
    }
    u8(0);
    char b[8];
    std::memcpy(b, &v, sizeof v);
    out_.append(b, sizeof b);
  }
  void pose(const Eigen::Isometry3d& X) {
    if (X.matrix() == Eigen::Matrix4d::Identity()) {
      u8(0);
      return;
    }
    const Eigen::Matrix3d R = X.linear();
    u8(1);
    for (int i = 0; i < 3; ++i) num(X.translation()[i]);
    const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
    const double roll = std::atan2(R(2, 1), R(2, 2));
    const double yaw = std::atan2(R(1, 0), R(0, 0));
    num(roll);
    num(pitch);
    num(yaw);
  }
  void geometry(const Geometry& g) {
    u8(static_cast<unsigned>(g.type));
    switch (g.type) {
      case GeometryType::kBox: for (int i = 0; i < 3; ++i) num(g.box_size[i]); break;
      case GeometryType::kCylinder: num(g.radius); num(g.length); break;
      case GeometryType::kSphere: num(g.radius); break;
      case GeometryType::kPlane:
        for (int i = 0; i < 3; ++i) num(g.plane_normal[i]);
        for (int i = 0; i < 2; ++i) num(g.plane_size[i]);
        break;
      case GeometryType::kMesh: {
        unsigned file = 3;
        for (unsigned k = 0; k < 4; ++k)
          if (g.mesh_path == source_dir_ + "/" + kMeshFiles[k]) file = k;
        u8(file);
        for (int i = 0; i < 3; ++i) num(g.mesh_scale[i]);
        break;
      }
    }
  }
  std::string world(const WorldDesc& w) {
    out_.clear();
    u8(static_cast<unsigned>(w.models.size()));
    for (const ModelDesc& m : w.models) {
      u8((m.is_static ? 1u : 0u) | (m.fiducial_id ? 2u : 0u));
      if (m.fiducial_id) u8(static_cast<unsigned>(static_cast<std::uint8_t>(static_cast<std::int8_t>(*m.fiducial_id))));
      pose(m.X_WM);
      u8(static_cast<unsigned>(m.links.size()));
      for (const LinkDesc& l : m.links) {
        pose(l.X_ML);
        if (!m.is_static) {
          num(l.mass_kg);
          for (int i = 0; i < 3; ++i) num(l.inertia_diag[i]);
          pose(l.X_LI);
        }
        u8(static_cast<unsigned>(l.collisions.size()));
        for (const CollisionDesc& c : l.collisions) {
          pose(c.X_LC);
          geometry(c.geometry);
          num(c.laser_retro);
          num(c.friction);
        }
        u8(static_cast<unsigned>(l.visuals.size()));
        for (const VisualDesc& v : l.visuals) {
          pose(v.X_LV);
          geometry(v.geometry);
          u8(1);
          for (float k : v.color) num(static_cast<double>(k));
        }
      }
    }
    return out_;
  }

 private:
  void i16(std::int16_t v) {
    const auto u = static_cast<std::uint16_t>(v);
    u8(u & 0xff);
    u8(u >> 8);
  }
  std::string source_dir_;
  std::string out_;
};

}  // namespace fuselab::fuzz
