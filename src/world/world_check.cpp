#include "world/world_check.h"

#include <cmath>
#include <map>
#include <tuple>

#include "core/error.h"
#include "core/format.h"

namespace fuselab {

bool DescPlace::operator<(const DescPlace& o) const {
  return std::make_tuple(static_cast<int>(part), model, link, index, static_cast<int>(field)) <
         std::make_tuple(static_cast<int>(o.part), o.model, o.link, o.index, static_cast<int>(o.field));
}

namespace {

using Field = DescPlace::Field;
using Part = DescPlace::Part;

class Checker {
 public:
  Checker(const WorldDesc& w, const DescLineOf& line_of) : w_(w), line_of_(line_of) {}

  /// Throws `WHO: what`, WHO naming the place's model, link and collision or visual (built only
  /// here: checking a valid world builds no strings).
  [[noreturn]] void fail(const DescPlace& at, const std::string& what) const { fail_whole(at, who(at) + ": " + what); }

  [[noreturn]] void fail_whole(const DescPlace& at, const std::string& message) const {
    int line = 0;
    if (line_of_) line = line_of_(at);
    else if (at.model >= 0) line = w_.models[static_cast<std::size_t>(at.model)].source_line;
    throw InputError(w_.file, line, message);
  }

  std::string who(const DescPlace& at) const {
    if (at.model < 0) return "world '" + w_.name + "'";
    const ModelDesc& m = w_.models[static_cast<std::size_t>(at.model)];
    std::string s = "model '" + m.name + "'";
    if (at.part == Part::kModel || at.link < 0) return s;
    const LinkDesc& l = m.links[static_cast<std::size_t>(at.link)];
    s += " link '" + l.name + "'";
    if (at.part == Part::kCollision) s += " collision '" + l.collisions[static_cast<std::size_t>(at.index)].name + "'";
    if (at.part == Part::kVisual) s += " visual '" + l.visuals[static_cast<std::size_t>(at.index)].name + "'";
    return s;
  }

  void pose(const DescPlace& at, const Eigen::Isometry3d& X, const char* what) const {
    const Eigen::Matrix4d& m = X.matrix();
    if (!m.allFinite()) fail(at, std::string() + what + " must be finite");
    if (m(3, 0) != 0.0 || m(3, 1) != 0.0 || m(3, 2) != 0.0 || m(3, 3) != 1.0)
      fail(at, std::string() + what + " must be a rigid transform (last row 0 0 0 1)");
    const Eigen::Matrix3d R = X.linear();
    if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 || R.determinant() < 0.0)
      fail(at, std::string() + what + " must be a rotation (orthonormal, determinant +1)");
    for (int i = 0; i < 3; ++i)
      if (std::abs(X.translation()[i]) > kMaxLengthM)
        fail(at, std::string() + what + " must lie within " + format_double(kMaxLengthM) + " m of the origin, got " +
                     format_double(X.translation()[i]));
  }

  void length(const DescPlace& at, double v, const char* what) const {
    if (!std::isfinite(v) || v <= 0.0) fail(at, std::string() + what + " must be a positive finite number, got " + format_double(v));
    if (v < kMinLengthM || v > kMaxLengthM)
      fail(at, std::string() + what + " must be within [" + format_double(kMinLengthM) + ", " + format_double(kMaxLengthM) +
                   "] m, got " + format_double(v));
  }

  void geometry(DescPlace at, const Geometry& g, bool is_static) const {
    switch (g.type) {
      case GeometryType::kBox:
        at.field = Field::kBoxSize;
        for (int i = 0; i < 3; ++i) length(at, g.box_size[i], "box size");
        return;
      case GeometryType::kCylinder:
        at.field = Field::kCylinderRadius;
        length(at, g.radius, "cylinder radius");
        at.field = Field::kCylinderLength;
        length(at, g.length, "cylinder length");
        return;
      case GeometryType::kSphere:
        at.field = Field::kSphereRadius;
        length(at, g.radius, "sphere radius");
        return;
      case GeometryType::kPlane: {
        at.field = Field::kPlaneNormal;
        const double n = g.plane_normal.allFinite() ? g.plane_normal.norm() : 0.0;
        if (!std::isfinite(n) || n < 1e-9) fail(at, "plane normal must be a non-zero finite vector");
        if (std::abs(n - 1.0) > 1e-9) fail(at, "plane normal must be a unit vector, got length " + format_double(n));
        at.field = Field::kPlaneSize;
        for (int i = 0; i < 2; ++i)
          if (!std::isfinite(g.plane_size[i]) || g.plane_size[i] <= 0.0)
            fail(at, "plane size must be a positive finite number, got " + format_double(g.plane_size[i]));
        if (!is_static) {
          at.field = Field::kGeometry;
          fail(at, "a plane can only be part of a static model");
        }
        return;
      }
      case GeometryType::kMesh:
        at.field = Field::kMeshScale;
        for (int i = 0; i < 3; ++i) {
          const double s = g.mesh_scale[i];
          if (!std::isfinite(s) || s <= 0.0) fail(at, "mesh scale must be a positive finite number, got " + format_double(s));
          if (s < kMinMeshScale || s > kMaxMeshScale)
            fail(at, "mesh scale must be within [" + format_double(kMinMeshScale) + ", " + format_double(kMaxMeshScale) +
                         "], got " + format_double(s));
        }
        at.field = Field::kMeshPath;
        if (g.mesh_path.empty()) fail(at, "mesh has no file");
        return;
    }
    at.field = Field::kGeometry;
    fail(at, "unknown geometry type " + std::to_string(static_cast<int>(g.type)));
  }

  void surface_value(const DescPlace& at, double v, const char* what) const {
    if (!std::isfinite(v) || v < 0.0) fail(at, std::string() + what + " must be a finite number >= 0, got " + format_double(v));
    if (v > kMaxSurfaceValue)
      fail(at, std::string() + what + " must be at most " + format_double(kMaxSurfaceValue) + ", got " + format_double(v));
  }

  void link(int mi, int li, const ModelDesc& m, const LinkDesc& l) const {
    DescPlace at{Part::kLink, mi, li, -1, Field::kPose};
    pose(at, l.X_ML, "pose");
    if (!m.is_static) {
      at.field = Field::kMass;
      if (!std::isfinite(l.mass_kg) || l.mass_kg <= 0.0)
        fail(at, "a non-static model needs mass > 0, got " + format_double(l.mass_kg) + " kg");
      if (l.mass_kg < kMinMassKg || l.mass_kg > kMaxMassKg)
        fail(at, "mass must be within [" + format_double(kMinMassKg) + ", " + format_double(kMaxMassKg) + "] kg, got " +
                     format_double(l.mass_kg) + " kg");
      at.field = Field::kInertia;
      if (!l.inertia_diag.allFinite() || l.inertia_diag.minCoeff() < 0.0)
        fail(at, "inertia must be finite and positive semi-definite");
      if (l.inertia_diag.maxCoeff() > kMaxInertiaKgM2)
        fail(at, "inertia must be at most " + format_double(kMaxInertiaKgM2) + " kg m², got " +
                     format_double(l.inertia_diag.maxCoeff()));
      at.field = Field::kInertialPose;
      pose(at, l.X_LI, "inertial pose");
    }
    for (std::size_t ci = 0; ci < l.collisions.size(); ++ci) {
      const CollisionDesc& c = l.collisions[ci];
      DescPlace cat{Part::kCollision, mi, li, static_cast<int>(ci), Field::kPose};
      pose(cat, c.X_LC, "pose");
      geometry(cat, c.geometry, m.is_static);
      cat.field = Field::kLaserRetro;
      surface_value(cat, c.laser_retro, "laser_retro");
      cat.field = Field::kFriction;
      surface_value(cat, c.friction, "friction mu");
    }
    for (std::size_t vi = 0; vi < l.visuals.size(); ++vi) {
      const VisualDesc& v = l.visuals[vi];
      DescPlace vat{Part::kVisual, mi, li, static_cast<int>(vi), Field::kPose};
      pose(vat, v.X_LV, "pose");
      // A visual is drawn, never simulated: a plane may be part of any model.
      geometry(vat, v.geometry, true);
      vat.field = Field::kColor;
      for (float k : v.color)
        if (!std::isfinite(k) || k < 0.0f || k > 1.0f) fail(vat, "diffuse colour components must be in [0, 1]");
    }
  }

  void run() const {
    std::map<int, int> seen;  // fiducial id → model index
    for (std::size_t i = 0; i < w_.models.size(); ++i) {
      const ModelDesc& m = w_.models[i];
      const int mi = static_cast<int>(i);
      pose(DescPlace{Part::kModel, mi, -1, -1, Field::kPose}, m.X_WM, "pose");
      if (m.fiducial_id) {
        const DescPlace at{Part::kModel, mi, -1, -1, Field::kFiducialId};
        const int id = *m.fiducial_id;
        if (id < 0 || id > 63) fail(at, "fiducial id " + std::to_string(id) + " is outside 0..63");
        const auto [it, fresh] = seen.emplace(id, mi);
        if (!fresh)
          fail_whole(at, "fiducial id " + std::to_string(id) + " of model '" + m.name + "' is already used by model '" +
                       w_.models[static_cast<std::size_t>(it->second)].name + "'");
      }
      for (std::size_t li = 0; li < m.links.size(); ++li) link(mi, static_cast<int>(li), m, m.links[li]);
    }
  }

 private:
  const WorldDesc& w_;
  const DescLineOf& line_of_;
};

}  // namespace

void check_world_desc(const WorldDesc& w, const DescLineOf& line_of) { Checker(w, line_of).run(); }

}  // namespace fuselab
