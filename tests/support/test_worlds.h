#pragma once
/// \file Hand-built worlds for tests (and benchmarks): poses, one-body models, walls, a corridor room and
/// random arenas. Header-only, with no test framework in it, so that bench/ can use it too.
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/angles.h"
#include "core/rng.h"
#include "world/world_desc.h"

namespace fuselab::test {

/// The pose at (x, y, z) turned by `yaw` about z (unit: metres, radians).
inline Eigen::Isometry3d pose(double x, double y, double z, double yaw = 0.0) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return X;
}

inline Geometry box_geometry(double sx, double sy, double sz) {
  Geometry g;
  g.type = GeometryType::kBox;
  g.box_size = Eigen::Vector3d(sx, sy, sz);
  return g;
}
inline Geometry cylinder_geometry(double radius, double length) {
  Geometry g;
  g.type = GeometryType::kCylinder;
  g.radius = radius;
  g.length = length;
  return g;
}
inline Geometry sphere_geometry(double radius) {
  Geometry g;
  g.type = GeometryType::kSphere;
  g.radius = radius;
  return g;
}

/// A model of one link ("link") with one collision at the link frame: static, or dynamic of 1 kg.
inline ModelDesc one_body(const std::string& name, const Eigen::Isometry3d& X_WM, const Geometry& g, bool is_static = true) {
  ModelDesc m;
  m.name = name;
  m.is_static = is_static;
  m.X_WM = X_WM;
  LinkDesc l;
  l.name = "link";
  l.mass_kg = is_static ? 0.0 : 1.0;
  CollisionDesc c;
  c.geometry = g;
  l.collisions.push_back(c);
  m.links.push_back(l);
  return m;
}

/// A static wall 1 m high and `t` thick whose centre line runs from (x0, y0) to (x1, y1), on the ground.
inline ModelDesc wall_between(const std::string& name, double x0, double y0, double x1, double y1, double t = 0.1) {
  const double len = std::hypot(x1 - x0, y1 - y0);
  return one_body(name, pose((x0 + x1) / 2, (y0 + y1) / 2, 0.5, std::atan2(y1 - y0, x1 - x0)), box_geometry(len, t, 1.0));
}

/// One static wall, 0.1 m thick, 40 m long and 1 m high, whose near face is the line x = d.
inline WorldDesc wall_facing_at(double d) {
  WorldDesc w;
  w.models.push_back(one_body("wall", pose(d + 0.05, 0.0, 0.5), box_geometry(0.1, 40.0, 1.0)));
  return w;
}

/// Three parallel corridors (clear widths 0.8, 1.2, 1.8 m, 6 m long, walls 0.2 m thick) between a start
/// and a goal area, inside a 16 × 12 m room: the kind of world scenario 1 uses.
inline WorldDesc corridor_room() {
  WorldDesc d;
  d.models.push_back(wall_between("north", -8, 6, 8, 6));
  d.models.push_back(wall_between("south", -8, -6, 8, -6));
  d.models.push_back(wall_between("west", -8, -6, -8, 6));
  d.models.push_back(wall_between("east", 8, -6, 8, 6));
  double y = -4.0;
  int k = 0;
  for (double w : {0.8, 1.2, 1.8}) {
    d.models.push_back(wall_between("c" + std::to_string(k++), -3, y, 3, y, 0.2));
    y += w + 0.2;
    d.models.push_back(wall_between("c" + std::to_string(k++), -3, y, 3, y, 0.2));
    y += 1.5;
  }
  return d;
}

/// `n` random obstacles (boxes at any yaw, upright cylinders, 1 m high) in a square room of half-size
/// `half` (0: max(5, sqrt(2 n)) m), none overlapping another or the room's walls, and none within
/// `clear_radius_m` of the origin (room for the sensor there). Seeded: the same arguments give the same world.
inline WorldDesc random_arena(int n, std::uint64_t seed, double half = 0.0, double clear_radius_m = 1.0) {
  if (half == 0.0) half = std::max(5.0, std::sqrt(n * 2.0));
  Rng rng(seed);
  WorldDesc d;
  d.models.push_back(wall_between("north", -half, half, half, half));
  d.models.push_back(wall_between("south", -half, -half, half, -half));
  d.models.push_back(wall_between("west", -half, -half, -half, half));
  d.models.push_back(wall_between("east", half, -half, half, half));
  std::vector<Eigen::Vector3d> placed;  // x, y, bounding radius
  int tries = 0;
  while (static_cast<int>(placed.size()) < n && tries++ < 100000) {
    const double r = rng.uniform(0.1, 0.4);
    const double x = rng.uniform(-half + 0.6, half - 0.6), y = rng.uniform(-half + 0.6, half - 0.6);
    bool free = std::hypot(x, y) > clear_radius_m;
    for (const auto& p : placed) free = free && std::hypot(p.x() - x, p.y() - y) > p.z() + r + 0.05;
    if (!free) continue;
    placed.emplace_back(x, y, r);
    const std::string name = "o" + std::to_string(placed.size());
    if (rng.uniform() < 0.5) {
      const double s = r * std::sqrt(2.0) * rng.uniform(0.6, 1.0);
      d.models.push_back(one_body(name, pose(x, y, 0.5, rng.uniform(-kPi, kPi)), box_geometry(s, r * std::sqrt(2.0), 1.0)));
    } else {
      d.models.push_back(one_body(name, pose(x, y, 0.5, 0.0), cylinder_geometry(r, 1.0)));
    }
  }
  return d;
}

}  // namespace fuselab::test
