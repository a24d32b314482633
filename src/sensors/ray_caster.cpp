#include "sensors/ray_caster.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/angles.h"

namespace fuselab {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// cast_fan's angular pass visits every static primitive once a cast: above this many, the grid walk.
constexpr std::size_t kFanMaxPrims = 2048;
// ... and sorts those in reach nearest first when there are at most this many
constexpr std::size_t kFanSortMax = 64;

// Closest hit that also keeps the compound child index (Bullet reports it as the triangle index of
// the local shape info for compounds).
struct ClosestWithChild : btCollisionWorld::ClosestRayResultCallback {
  ClosestWithChild(const btVector3& from, const btVector3& to) : ClosestRayResultCallback(from, to) {}
  int child = -1;
  btScalar addSingleResult(btCollisionWorld::LocalRayResult& r, bool normal_in_world) override {
    const btScalar f = ClosestRayResultCallback::addSingleResult(r, normal_in_world);
    child = -1;
    if (r.m_localShapeInfo && r.m_collisionObject->getCollisionShape()->isCompound())
      child = r.m_localShapeInfo->m_triangleIndex;
    return f;
  }
};

// Which objects a sensor ray sees: the same test as RayResultCallback::needsCollision with the
// callback's group set to every bit.
bool ray_sees(const btCollisionObject* o, int mask) {
  const btBroadphaseProxy* p = o->getBroadphaseHandle();
  if (!p) return false;
  return (p->m_collisionFilterGroup & mask) != 0 && (btBroadphaseProxy::AllFilter & p->m_collisionFilterMask) != 0;
}

bool is_static(const btCollisionObject* o) {
  return o->isStaticObject() && !o->isKinematicObject();
}

// One 2-D primitive of the scan plane's slice.
struct Prim {
  enum Kind : std::uint8_t { kSegment, kCircle, kBullet };
  Kind kind = kSegment;
  double ax = 0, ay = 0, bx = 0, by = 0;  // segment a→b; circle: centre (ax, ay), radius bx
  double minx = 0, miny = 0, maxx = 0, maxy = 0;
  const btCollisionObject* object = nullptr;
  int child = -1;
  const btCollisionShape* shape = nullptr;  // kBullet: the shape and its world pose
  btTransform X_WS = btTransform::getIdentity();
};

// The closed z interval over which a slice stays the same.
struct Band {
  double lo = -kInf, hi = kInf;
  void keep(double a, double b) {
    lo = std::max(lo, a);
    hi = std::min(hi, b);
  }
};

constexpr double kBandEps = 1e-12;
// A box or cylinder axis counts as vertical for caching when its tilt is below this: the slice then
// changes by less than this times the shape's size over its z range (sub-micrometre).
constexpr double kPrismTilt = 1e-7;

class Slicer {
 public:
  Slicer(double z, std::vector<Prim>& out, Band& band) : z_(z), out_(out), band_(band) {}

  void shape(const btCollisionShape* s, const btTransform& X_WS_bt, const btCollisionObject* obj, int child) {
    const Eigen::Isometry3d X_WS = from_bt(X_WS_bt);
    switch (s->getShapeType()) {
      case BOX_SHAPE_PROXYTYPE:
        box(static_cast<const btBoxShape*>(s), X_WS, obj, child);
        return;
      case CYLINDER_SHAPE_PROXYTYPE:
        if (cylinder(static_cast<const btCylinderShape*>(s), X_WS, obj, child)) return;
        break;
      case SPHERE_SHAPE_PROXYTYPE:
        sphere(static_cast<const btSphereShape*>(s), X_WS, obj, child);
        return;
      case COMPOUND_SHAPE_PROXYTYPE: {
        const auto* c = static_cast<const btCompoundShape*>(s);
        for (int i = 0; i < c->getNumChildShapes(); ++i)
          shape(c->getChildShape(i), X_WS_bt * c->getChildTransform(i), obj, child >= 0 ? child : i);
        return;
      }
      case TRIANGLE_MESH_SHAPE_PROXYTYPE:
        mesh(static_cast<const btConcaveShape*>(s), X_WS_bt, obj, child);
        return;
      default:
        break;
    }
    fallback(s, X_WS_bt, obj, child);
  }

 private:
  void band_inside(double zmin, double zmax) { band_.keep(zmin + kBandEps, zmax - kBandEps); }
  // z range of a prism shape: the slice is the same anywhere inside, and empty anywhere outside.
  bool prism_range(double zmin, double zmax) {
    if (z_ > zmin && z_ < zmax) {
      band_inside(zmin, zmax);
      return true;
    }
    if (z_ >= zmax) band_.keep(z_ > zmax ? zmax + kBandEps : z_, kInf);
    else band_.keep(-kInf, z_ < zmin ? zmin - kBandEps : z_);
    if (z_ == zmax || z_ == zmin) band_.keep(z_, z_);
    return false;
  }
  void exact_only() { band_.keep(z_, z_); }

  void segment(double ax, double ay, double bx, double by, const btCollisionObject* obj, int child) {
    Prim p;
    p.kind = Prim::kSegment;
    p.ax = ax, p.ay = ay, p.bx = bx, p.by = by;
    p.minx = std::min(ax, bx), p.maxx = std::max(ax, bx);
    p.miny = std::min(ay, by), p.maxy = std::max(ay, by);
    p.object = obj, p.child = child;
    out_.push_back(p);
  }
  void circle(double cx, double cy, double r, const btCollisionObject* obj, int child) {
    Prim p;
    p.kind = Prim::kCircle;
    p.ax = cx, p.ay = cy, p.bx = r;
    p.minx = cx - r, p.maxx = cx + r, p.miny = cy - r, p.maxy = cy + r;
    p.object = obj, p.child = child;
    out_.push_back(p);
  }

  void box(const btBoxShape* s, const Eigen::Isometry3d& X_WS, const btCollisionObject* obj, int child) {
    const btVector3 h_bt = s->getHalfExtentsWithMargin();
    const Eigen::Vector3d h(h_bt.x(), h_bt.y(), h_bt.z());
    const Eigen::Matrix3d& R = X_WS.linear();
    Eigen::Vector3d c[8];
    double zmin = kInf, zmax = -kInf;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d l((k & 1) ? h.x() : -h.x(), (k & 2) ? h.y() : -h.y(), (k & 4) ? h.z() : -h.z());
      c[k] = X_WS * l;
      zmin = std::min(zmin, c[k].z());
      zmax = std::max(zmax, c[k].z());
    }
    // Is one of the box's axes vertical? Then its slice is one polygon over its whole z range.
    int vertical = -1;
    for (int a = 0; a < 3; ++a) {
      const int b = (a + 1) % 3, d = (a + 2) % 3;
      if (std::abs(R(2, b)) < kPrismTilt && std::abs(R(2, d)) < kPrismTilt) vertical = a;
    }
    if (z_ <= zmin || z_ >= zmax) {
      prism_range(zmin, zmax);
      return;
    }
    if (vertical >= 0) band_inside(zmin, zmax);
    else exact_only();
    // the plane cuts the edges whose ends lie on either side of it
    static constexpr int kEdges[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                                          {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
    double px[12], py[12];
    int n = 0;
    for (const auto& e : kEdges) {
      const Eigen::Vector3d& a = c[e[0]];
      const Eigen::Vector3d& b = c[e[1]];
      const double da = a.z() - z_, db = b.z() - z_;
      if (da == 0.0 && db == 0.0) continue;  // an edge in the plane: its ends come from other edges
      if ((da <= 0.0 && db > 0.0) || (da > 0.0 && db <= 0.0) || (da < 0.0 && db >= 0.0) || (da >= 0.0 && db < 0.0)) {
        const double t = da / (da - db);
        const double x = a.x() + t * (b.x() - a.x()), y = a.y() + t * (b.y() - a.y());
        bool dup = false;
        for (int i = 0; i < n; ++i)
          if (std::abs(px[i] - x) < 1e-12 && std::abs(py[i] - y) < 1e-12) dup = true;
        if (!dup) px[n] = x, py[n] = y, ++n;
      }
    }
    if (n < 3) return;
    // order the (convex) polygon's corners around its centroid
    double cx = 0, cy = 0;
    for (int i = 0; i < n; ++i) cx += px[i], cy += py[i];
    cx /= n, cy /= n;
    int order[12];
    double ang[12];
    for (int i = 0; i < n; ++i) order[i] = i, ang[i] = std::atan2(py[i] - cy, px[i] - cx);
    std::sort(order, order + n, [&](int a, int b) { return ang[a] < ang[b]; });
    for (int i = 0; i < n; ++i) {
      const int a = order[i], b = order[(i + 1) % n];
      segment(px[a], py[a], px[b], py[b], obj, child);
    }
  }

  bool cylinder(const btCylinderShape* s, const Eigen::Isometry3d& X_WS, const btCollisionObject* obj, int child) {
    const int up = s->getUpAxis();
    const Eigen::Vector3d axis = X_WS.linear().col(up);
    if (std::abs(axis.x()) >= kPrismTilt || std::abs(axis.y()) >= kPrismTilt) return false;  // tilted: Bullet
    const btVector3 h = s->getHalfExtentsWithMargin();
    const double half = h[up];
    const double r = s->getRadius();
    const Eigen::Vector3d c = X_WS.translation();
    if (prism_range(c.z() - half, c.z() + half)) circle(c.x(), c.y(), r, obj, child);
    return true;
  }

  void sphere(const btSphereShape* s, const Eigen::Isometry3d& X_WS, const btCollisionObject* obj, int child) {
    const double r = s->getRadius();
    const Eigen::Vector3d c = X_WS.translation();
    const double dz = z_ - c.z();
    if (std::abs(dz) >= r) {
      prism_range(c.z() - r, c.z() + r);
      return;
    }
    exact_only();
    circle(c.x(), c.y(), std::sqrt(r * r - dz * dz), obj, child);
  }

  struct TriangleSlicer : btTriangleCallback {
    Slicer* self = nullptr;
    Eigen::Isometry3d X_WS;
    const btCollisionObject* obj = nullptr;
    int child = -1;
    double zmin = kInf, zmax = -kInf;
    void processTriangle(btVector3* tri, int, int) override {
      Eigen::Vector3d v[3];
      for (int k = 0; k < 3; ++k) {
        v[k] = X_WS * Eigen::Vector3d(tri[k].x(), tri[k].y(), tri[k].z());
        zmin = std::min(zmin, v[k].z());
        zmax = std::max(zmax, v[k].z());
      }
      const double z = self->z_;
      double px[3], py[3];
      int n = 0;
      for (int k = 0; k < 3 && n < 2; ++k) {
        const Eigen::Vector3d& a = v[k];
        const Eigen::Vector3d& b = v[(k + 1) % 3];
        const double da = a.z() - z, db = b.z() - z;
        if ((da < 0.0 && db >= 0.0) || (da >= 0.0 && db < 0.0)) {
          const double t = da / (da - db);
          px[n] = a.x() + t * (b.x() - a.x()), py[n] = a.y() + t * (b.y() - a.y());
          ++n;
        }
      }
      if (n == 2 && (px[0] != px[1] || py[0] != py[1])) self->segment(px[0], py[0], px[1], py[1], obj, child);
    }
  };

  void mesh(const btConcaveShape* s, const btTransform& X_WS_bt, const btCollisionObject* obj, int child) {
    TriangleSlicer cb;
    cb.self = this;
    cb.X_WS = from_bt(X_WS_bt);
    cb.obj = obj;
    cb.child = child;
    btVector3 lo, hi;
    s->getAabb(btTransform::getIdentity(), lo, hi);
    s->processAllTriangles(&cb, lo - btVector3(1, 1, 1), hi + btVector3(1, 1, 1));
    // a mesh's slice moves with the plane unless the plane misses it entirely
    if (z_ < cb.zmin || z_ > cb.zmax) prism_range(cb.zmin, cb.zmax);
    else exact_only();
  }

  void fallback(const btCollisionShape* s, const btTransform& X_WS_bt, const btCollisionObject* obj, int child) {
    btVector3 lo, hi;
    s->getAabb(X_WS_bt, lo, hi);
    // Bullet answers each ray at the true height, so the entry holds over the shape's z range
    if (!prism_range(lo.z(), hi.z()) && !(z_ == lo.z() || z_ == hi.z())) return;
    Prim p;
    p.kind = Prim::kBullet;
    p.minx = lo.x(), p.miny = lo.y(), p.maxx = hi.x(), p.maxy = hi.y();
    p.object = obj, p.child = child, p.shape = s, p.X_WS = X_WS_bt;
    out_.push_back(p);
  }

  double z_;
  std::vector<Prim>& out_;
  Band& band_;
};

// A uniform grid over the primitives' 2-D bounds (cells hold primitive indices, CSR layout).
// Primitives with unbounded extents (planes) are kept apart and tested by every ray.
struct Grid {
  // A primitive's geometry copied into each cell it touches, so that a ray reads cells sequentially.
  struct Item {
    double ax, ay, bx, by;
    std::uint32_t index;
    std::uint32_t kind;
  };
  double x0 = 0, y0 = 0, cell = 1, inv_cell = 1;
  int nx = 0, ny = 0;
  std::vector<std::uint32_t> start, unbounded;
  std::vector<Item> items;
  std::vector<std::uint32_t> fill;  // build scratch, kept so that rebuilding a grid reuses its memory

  void build(const std::vector<Prim>& prims) {
    nx = ny = 0;
    start.clear(), items.clear(), unbounded.clear();
    double lx = kInf, ly = kInf, hx = -kInf, hy = -kInf;
    std::size_t bounded = 0;
    for (std::size_t i = 0; i < prims.size(); ++i) {
      const Prim& p = prims[i];
      if (!(std::abs(p.minx) < 1e6 && std::abs(p.maxx) < 1e6 && std::abs(p.miny) < 1e6 && std::abs(p.maxy) < 1e6)) {
        unbounded.push_back(static_cast<std::uint32_t>(i));
        continue;
      }
      lx = std::min(lx, p.minx), ly = std::min(ly, p.miny), hx = std::max(hx, p.maxx), hy = std::max(hy, p.maxy);
      ++bounded;
    }
    if (bounded == 0) return;
    const double w = std::max(hx - lx, 1e-3), h = std::max(hy - ly, 1e-3);
    // about four primitives' worth of area per cell, within sane limits
    cell = std::clamp(std::sqrt(1.0 * w * h / static_cast<double>(bounded)), 0.2, 4.0);
    nx = std::clamp(static_cast<int>(std::ceil(w / cell)), 1, 512);
    ny = std::clamp(static_cast<int>(std::ceil(h / cell)), 1, 512);
    cell = std::max(w / nx, h / ny) * (1.0 + 1e-9);
    inv_cell = 1.0 / cell;
    x0 = lx - 1e-9, y0 = ly - 1e-9;
    start.assign(static_cast<std::size_t>(nx) * ny + 1, 0);
    // two passes: count, then fill
    for (int pass = 0; pass < 2; ++pass) {
      if (pass == 1) {
        for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
        items.assign(start.back(), Item{0, 0, 0, 0, 0, 0});
        fill.assign(start.begin(), start.end() - 1);
      }
      for (std::size_t i = 0; i < prims.size(); ++i) {
        const Prim& p = prims[i];
        if (std::find(unbounded.begin(), unbounded.end(), i) != unbounded.end()) continue;
        const int i0 = cell_x(p.minx - 1e-9), i1 = cell_x(p.maxx + 1e-9);
        const int j0 = cell_y(p.miny - 1e-9), j1 = cell_y(p.maxy + 1e-9);
        for (int j = j0; j <= j1; ++j)
          for (int k = i0; k <= i1; ++k) {
            if (p.kind == Prim::kSegment && !segment_touches_cell(p, k, j)) continue;
            const std::size_t c = static_cast<std::size_t>(j) * nx + k;
            if (pass == 0) ++start[c + 1];
            else items[fill[c]++] = Item{p.ax, p.ay, p.bx, p.by, static_cast<std::uint32_t>(i), p.kind};
          }
      }
    }
  }
  int cell_x(double x) const { return std::clamp(static_cast<int>(std::floor((x - x0) * inv_cell)), 0, nx - 1); }
  int cell_y(double y) const { return std::clamp(static_cast<int>(std::floor((y - y0) * inv_cell)), 0, ny - 1); }
  // conservative: the segment's line passes between the (slightly grown) cell's corners
  bool segment_touches_cell(const Prim& p, int i, int j) const {
    const double e = 1e-9 + 1e-9 * cell;
    const double cx0 = x0 + i * cell - e, cy0 = y0 + j * cell - e, cx1 = cx0 + cell + 2 * e, cy1 = cy0 + cell + 2 * e;
    const double dx = p.bx - p.ax, dy = p.by - p.ay;
    auto side = [&](double x, double y) { return dx * (y - p.ay) - dy * (x - p.ax); };
    const double s0 = side(cx0, cy0), s1 = side(cx1, cy0), s2 = side(cx0, cy1), s3 = side(cx1, cy1);
    const double mn = std::min({s0, s1, s2, s3}), mx = std::max({s0, s1, s2, s3});
    return mn <= 0.0 && mx >= 0.0;
  }
};

// A primitive in cast_fan's reach: its squared distance from the origin, its index and the rays it
// may meet (indices lo..hi of two ranges, the second empty unless the first wraps past the fan's end)
struct FanItem {
  double d2;
  std::uint32_t k;
  long lo0, hi0, lo1, hi1;
};

struct Best {
  double t;
  std::int64_t prim = -1;
  int which = 0;  // 0 static, 1 dynamic
  Eigen::Vector3d normal_W{0, 0, 0};
};

}  // namespace

RayHit bullet_ray(const btCollisionWorld& world, const Eigen::Vector3d& from_W, const Eigen::Vector3d& to_W, int mask) {
  const btVector3 from = to_bt(from_W), to = to_bt(to_W);
  ClosestWithChild cb(from, to);
  cb.m_collisionFilterGroup = btBroadphaseProxy::AllFilter;
  cb.m_collisionFilterMask = mask;
  world.rayTest(from, to, cb);
  RayHit h;
  const double len = (to_W - from_W).norm();
  if (!cb.hasHit()) {
    h.range_m = len;
    return h;
  }
  h.range_m = static_cast<double>(cb.m_closestHitFraction) * len;
  h.object = cb.m_collisionObject;
  h.child = cb.child;
  h.normal_W = from_bt(cb.m_hitNormalWorld).normalized();
  return h;
}

struct PlanarRayCaster::Impl {
  // static cache
  bool valid = false;
  std::uint64_t version = 0;
  int num_objects = -1;
  Band band;
  std::vector<Prim> static_prims;
  Grid static_grid;
  std::vector<const btCollisionObject*> dynamic_objects;
  // per cast
  std::vector<Prim> dynamic_prims;
  Grid dynamic_grid;
  std::vector<std::uint32_t> stamp_static, stamp_dynamic;
  std::uint32_t ray_id = 0;
  bool fan_ok = false;      // the static slice suits cast_fan's angular pass
  bool any_dynamic = false;
  std::vector<Best> best;   // each ray's closest hit so far
  std::vector<FanItem> fan_items;  // cast_fan: the primitives in reach, nearest first
};

PlanarRayCaster::PlanarRayCaster(World& world, int mask) : world_(&world), mask_(mask), impl_(std::make_unique<Impl>()) {}
PlanarRayCaster::~PlanarRayCaster() = default;

namespace {

// Tests one primitive; updates best when it is hit closer.
// kSliceTies: a hit at exactly the best range also wins when its primitive comes first in the slice
// (cast_fan tests primitives nearest first, and answers as if it had tested them in slice order).
template <bool kSliceTies = false>
inline void test_prim(std::uint32_t kind, double pax, double pay, double pbx, double pby, const Prim& p, double ox,
                      double oy, double oz, double dx, double dy, Best& best, int which, std::int64_t index,
                      std::uint64_t& fallback_tests) {
  switch (kind) {
    case Prim::kSegment: {
      const double ex = pbx - pax, ey = pby - pay;
      const double den = dx * ey - dy * ex;
      if (den == 0.0) return;  // parallel: grazing along the edge, the neighbouring edges decide
      const double qx = pax - ox, qy = pay - oy;
      const double t = (qx * ey - qy * ex) / den;
      if (!(t >= 0.0 && (t < best.t || (kSliceTies && t == best.t && index < best.prim)))) return;
      const double s = (qx * dy - qy * dx) / den;
      if (s < 0.0 || s > 1.0) return;
      best.t = t, best.prim = index, best.which = which;
      const double inv = 1.0 / std::sqrt(ex * ex + ey * ey);
      double nx = -ey * inv, ny = ex * inv;
      if (nx * dx + ny * dy > 0.0) nx = -nx, ny = -ny;
      best.normal_W = Eigen::Vector3d(nx, ny, 0.0);
      return;
    }
    case Prim::kCircle: {
      const double cx = ox - pax, cy = oy - pay, r = pbx;
      const double b = cx * dx + cy * dy;
      const double c = cx * cx + cy * cy - r * r;
      const double disc = b * b - c;
      if (disc < 0.0) return;
      const double sq = std::sqrt(disc);
      double t = -b - sq;
      if (t < 0.0) t = -b + sq;  // origin inside: where the ray leaves the circle
      if (!(t >= 0.0 && (t < best.t || (kSliceTies && t == best.t && index < best.prim)))) return;
      best.t = t, best.prim = index, best.which = which;
      best.normal_W = Eigen::Vector3d((ox + t * dx - pax) / r, (oy + t * dy - pay) / r, 0.0);
      if (c < 0.0) best.normal_W = -best.normal_W;
      return;
    }
    case Prim::kBullet: {
      // the ray's slab test against the 2-D box first
      double t0 = 0.0, t1 = best.t;
      const double o[2] = {ox, oy}, d[2] = {dx, dy}, lo[2] = {p.minx, p.miny}, hi[2] = {p.maxx, p.maxy};
      for (int a = 0; a < 2; ++a) {
        if (d[a] == 0.0) {
          if (o[a] < lo[a] || o[a] > hi[a]) return;
          continue;
        }
        double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta), t1 = std::min(t1, tb);
        if (t0 > t1) return;
      }
      ++fallback_tests;
      const btVector3 from{btScalar(ox), btScalar(oy), btScalar(oz)};
      const btVector3 to(btScalar(ox + dx * best.t), btScalar(oy + dy * best.t), btScalar(oz));
      btCollisionWorld::ClosestRayResultCallback cb(from, to);
      btCollisionWorld::rayTestSingle(btTransform(btMatrix3x3::getIdentity(), from),
                                      btTransform(btMatrix3x3::getIdentity(), to),
                                      const_cast<btCollisionObject*>(p.object), p.shape, p.X_WS, cb);
      if (!cb.hasHit()) return;
      const double t = static_cast<double>(cb.m_closestHitFraction) * best.t;
      if (!(t < best.t)) return;
      best.t = t, best.prim = index, best.which = which;
      best.normal_W = from_bt(cb.m_hitNormalWorld).normalized();
      return;
    }
  }
}

// Walks one ray through a grid (Amanatides–Woo), testing every primitive of each cell once.
void walk(const Grid& g, const std::vector<Prim>& prims, std::vector<std::uint32_t>& stamp, std::uint32_t ray_id,
          double ox, double oy, double oz, double dx, double dy, Best& best, int which, std::uint64_t& fallback_tests) {
  for (std::uint32_t i : g.unbounded) {
    const Prim& p = prims[i];
    test_prim(p.kind, p.ax, p.ay, p.bx, p.by, p, ox, oy, oz, dx, dy, best, which, i, fallback_tests);
  }
  if (g.nx == 0) return;
  // clip the ray to the grid's box
  double t0 = 0.0, t1 = best.t;
  const double o[2] = {ox, oy}, d[2] = {dx, dy};
  const double lo[2] = {g.x0, g.y0}, hi[2] = {g.x0 + g.nx * g.cell, g.y0 + g.ny * g.cell};
  for (int a = 0; a < 2; ++a) {
    if (d[a] == 0.0) {
      if (o[a] < lo[a] || o[a] > hi[a]) return;
      continue;
    }
    double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta), t1 = std::min(t1, tb);
  }
  if (t0 > t1) return;
  int ix = g.cell_x(ox + t0 * dx), iy = g.cell_y(oy + t0 * dy);
  const int sx = dx > 0 ? 1 : -1, sy = dy > 0 ? 1 : -1;
  double tmx = dx != 0.0 ? (g.x0 + (ix + (dx > 0 ? 1 : 0)) * g.cell - ox) / dx : kInf;
  double tmy = dy != 0.0 ? (g.y0 + (iy + (dy > 0 ? 1 : 0)) * g.cell - oy) / dy : kInf;
  const double tdx = dx != 0.0 ? g.cell / std::abs(dx) : kInf;
  const double tdy = dy != 0.0 ? g.cell / std::abs(dy) : kInf;
  for (;;) {
    const std::size_t c = static_cast<std::size_t>(iy) * g.nx + ix;
    for (std::uint32_t k = g.start[c]; k < g.start[c + 1]; ++k) {
      const Grid::Item& it = g.items[k];
      // segments and circles are cheaper to test again than to mark; Bullet's tests are marked
      if (it.kind == Prim::kBullet) {
        if (stamp[it.index] == ray_id) continue;
        stamp[it.index] = ray_id;
      }
      test_prim(it.kind, it.ax, it.ay, it.bx, it.by, prims[it.index], ox, oy, oz, dx, dy, best, which, it.index,
                fallback_tests);
    }
    const double t_exit = std::min(tmx, tmy);
    if (best.t <= t_exit || t_exit > t1) return;
    if (tmx < tmy) {
      ix += sx;
      if (ix < 0 || ix >= g.nx) return;
      tmx += tdx;
    } else {
      iy += sy;
      if (iy < 0 || iy >= g.ny) return;
      tmy += tdy;
    }
  }
}

// The next ray's stamp for the Bullet tests' marks.
void next_ray(std::uint32_t& ray_id, std::vector<std::uint32_t>& stamp_static, std::vector<std::uint32_t>& stamp_dynamic) {
  if (++ray_id == 0) {  // stamps wrapped around: start afresh
    std::fill(stamp_static.begin(), stamp_static.end(), 0);
    std::fill(stamp_dynamic.begin(), stamp_dynamic.end(), 0);
    ray_id = 1;
  }
}

// A ray's answer from its closest hit.
void finish(const Best& best, const std::vector<Prim>& static_prims, const std::vector<Prim>& dynamic_prims, RayHit& h) {
  h.range_m = best.t;
  if (best.prim < 0) {
    h.object = nullptr;
    h.child = -1;
    h.normal_W.setZero();
    return;
  }
  const Prim& p = (best.which == 0 ? static_prims : dynamic_prims)[static_cast<std::size_t>(best.prim)];
  h.object = p.object;
  h.child = p.child;
  h.normal_W = best.normal_W;
}

}  // namespace

void PlanarRayCaster::prepare(const Eigen::Vector3d& origin_W, double max_range_m) {
  Impl& m = *impl_;
  btDiscreteDynamicsWorld& bw = world_->bullet();
  const double z = origin_W.z();
  const int num_objects = bw.getNumCollisionObjects();
  // static slice: cached while the world's structure and the slice's z band hold
  if (!m.valid || m.version != world_->structure_version() || m.num_objects != num_objects || z < m.band.lo ||
      z > m.band.hi) {
    m.static_prims.clear();
    m.dynamic_objects.clear();
    m.band = Band{};
    Slicer slicer(z, m.static_prims, m.band);
    const btCollisionObjectArray& objs = bw.getCollisionObjectArray();
    for (int i = 0; i < num_objects; ++i) {
      const btCollisionObject* o = objs[i];
      if (!ray_sees(o, mask_)) continue;
      if (is_static(o)) slicer.shape(o->getCollisionShape(), o->getWorldTransform(), o, -1);
      else m.dynamic_objects.push_back(o);
    }
    m.static_grid.build(m.static_prims);
    m.stamp_static.assign(m.static_prims.size(), 0);
    m.fan_ok = m.static_prims.size() <= kFanMaxPrims && m.static_grid.unbounded.empty() &&
               std::all_of(m.static_prims.begin(), m.static_prims.end(), [](const Prim& p) { return p.kind != Prim::kBullet; });
    m.valid = true;
    m.version = world_->structure_version();
    m.num_objects = num_objects;
    ++stats_.static_slices;
    stats_.static_primitives = m.static_prims.size();
  }
  // dynamic bodies: sliced where they are now, those within reach only
  m.dynamic_prims.clear();
  {
    Band unused;
    Slicer slicer(z, m.dynamic_prims, unused);
    for (const btCollisionObject* o : m.dynamic_objects) {
      const btBroadphaseProxy* p = o->getBroadphaseHandle();
      const double ex = std::max({double(p->m_aabbMin.x()) - origin_W.x(), 0.0, origin_W.x() - double(p->m_aabbMax.x())});
      const double ey = std::max({double(p->m_aabbMin.y()) - origin_W.y(), 0.0, origin_W.y() - double(p->m_aabbMax.y())});
      if (ex * ex + ey * ey > max_range_m * max_range_m) continue;
      if (z < double(p->m_aabbMin.z()) || z > double(p->m_aabbMax.z())) continue;
      slicer.shape(o->getCollisionShape(), o->getWorldTransform(), o, -1);
    }
  }
  m.any_dynamic = !m.dynamic_prims.empty();
  if (m.any_dynamic) {
    m.dynamic_grid.build(m.dynamic_prims);
    m.stamp_dynamic.assign(m.dynamic_prims.size(), 0);
  }
  stats_.dynamic_primitives = m.dynamic_prims.size();
}


void PlanarRayCaster::cast(const Eigen::Vector3d& origin_W, const std::vector<Eigen::Vector2d>& dir_W,
                           double max_range_m, std::vector<RayHit>& out) {
  prepare(origin_W, max_range_m);
  Impl& m = *impl_;
  out.resize(dir_W.size());
  const double ox = origin_W.x(), oy = origin_W.y(), z = origin_W.z();
  for (std::size_t r = 0; r < dir_W.size(); ++r) {
    next_ray(m.ray_id, m.stamp_static, m.stamp_dynamic);
    const double dx = dir_W[r].x(), dy = dir_W[r].y();
    Best best{max_range_m};
    walk(m.static_grid, m.static_prims, m.stamp_static, m.ray_id, ox, oy, z, dx, dy, best, 0, stats_.fallback_tests);
    if (m.any_dynamic)
      walk(m.dynamic_grid, m.dynamic_prims, m.stamp_dynamic, m.ray_id, ox, oy, z, dx, dy, best, 1,
           stats_.fallback_tests);
    finish(best, m.static_prims, m.dynamic_prims, out[r]);
  }
  stats_.rays += dir_W.size();
}

void PlanarRayCaster::cast_fan(const Eigen::Vector3d& origin_W, double first_rad, double step_rad,
                               const std::vector<Eigen::Vector2d>& dir_W, double max_range_m, std::vector<RayHit>& out) {
  const std::size_t n = dir_W.size();
  const double span = step_rad * static_cast<double>(n > 0 ? n - 1 : 0);
  prepare(origin_W, max_range_m);
  Impl& m = *impl_;
  if (!m.fan_ok || n < 2 || !(step_rad > 0.0) || !(span < 2.0 * kPi - 1e-3)) {
    cast(origin_W, dir_W, max_range_m, out);
    return;
  }
  ++stats_.fan_casts;
  out.resize(n);
  m.best.assign(n, Best{max_range_m});
  const double ox = origin_W.x(), oy = origin_W.y(), z = origin_W.z();
  const double reach = max_range_m * (1.0 + 1e-9);
  const double two_pi = 2.0 * kPi;
  const long last = static_cast<long>(n) - 1;
  // Rays i0..i1 (fractional bounds) clamped to the fan, as whole indices lo..hi.
  const auto ray_range = [&](double i0, double i1, long& lo, long& hi) {
    lo = std::max(0L, static_cast<long>(std::ceil(std::max(i0, -1.0))));
    hi = std::min(last, static_cast<long>(std::floor(std::min(i1, static_cast<double>(n)))));
  };
  // Bounds that cover the angle error of coarse_atan2 (1e-7), of asin and of the rays' directions (1e-9).
  constexpr double kMargin = 1e-6;
  m.fan_items.clear();
  for (std::size_t k = 0; k < m.static_prims.size(); ++k) {
    const Prim& p = m.static_prims[k];
    double start = 0.0, width = 0.0;  // the angles from the origin that the primitive covers
    bool all = false;
    double d2 = 0.0;  // the squared distance of its nearest point
    if (p.kind == Prim::kSegment) {
      const double ax = p.ax - ox, ay = p.ay - oy, bx = p.bx - ox, by = p.by - oy;
      const double ex = bx - ax, ey = by - ay, len2 = ex * ex + ey * ey;
      // the segment's nearest point: a hit beyond max range is refused by the exact test anyway
      const double u = len2 > 0.0 ? std::clamp(-(ax * ex + ay * ey) / len2, 0.0, 1.0) : 0.0;
      const double nx = ax + u * ex, ny = ay + u * ey;
      d2 = nx * nx + ny * ny;
      if (d2 > reach * reach) continue;
      const double ra = std::sqrt(ax * ax + ay * ay), rb = std::sqrt(bx * bx + by * by);
      const double cr = ax * by - ay * bx;  // |A| |B| sin of the angle from A to B
      if (!(std::abs(cr) > 1e-5 * ra * rb)) {
        all = true;  // the origin (nearly) in line with the segment: every ray may meet it
      } else {
        const double aa = coarse_atan2(ay, ax), ab = coarse_atan2(by, bx);
        start = cr > 0.0 ? aa : ab;
        width = cr > 0.0 ? ab - aa : aa - ab;
        if (width < 0.0) width += two_pi;  // the true width is in (0, pi): well clear of the wrap
      }
    } else {  // circle
      const double cx = p.ax - ox, cy = p.ay - oy, r = p.bx;
      const double d = std::sqrt(cx * cx + cy * cy);
      if (d - r > reach) continue;
      d2 = d > r ? (d - r) * (d - r) : 0.0;
      if (!(r < d * (1.0 - 1e-6))) {
        all = true;  // the origin inside or on the circle
      } else {
        const double half = std::asin(r / d);
        start = coarse_atan2(cy, cx) - half;
        width = 2.0 * half;
      }
    }
    FanItem item{d2, static_cast<std::uint32_t>(k), 0, last, 0, -1};
    if (!all) {
      // the covered angles relative to the fan's first ray, from a in [0, 2 pi), and the rays inside
      double a = start - first_rad - kMargin;
      a -= two_pi * std::floor(a / two_pi);
      const double b = a + width + 2.0 * kMargin;
      ray_range(a / step_rad, b / step_rad, item.lo0, item.hi0);
      if (b >= two_pi) ray_range(0.0, (b - two_pi) / step_rad, item.lo1, item.hi1);
    }
    m.fan_items.push_back(item);
  }
  // Nearest first, among a few (sorting many costs more than it saves): a ray's first hit is then
  // mostly its last, and its normal is worked out once. Ties at one range go to the primitive first
  // in the slice whatever the order, so the answers are those of slice order.
  if (m.fan_items.size() <= kFanSortMax)
    std::sort(m.fan_items.begin(), m.fan_items.end(),
              [](const FanItem& x, const FanItem& y) { return x.d2 < y.d2 || (x.d2 == y.d2 && x.k < y.k); });
  for (const FanItem& item : m.fan_items) {
    const Prim& p = m.static_prims[item.k];
    const auto test_rays = [&](long lo, long hi) {
      for (long i = lo; i <= hi; ++i)
        test_prim<true>(p.kind, p.ax, p.ay, p.bx, p.by, p, ox, oy, z, dir_W[i].x(), dir_W[i].y(), m.best[i], 0,
                        static_cast<std::int64_t>(item.k), stats_.fallback_tests);
    };
    test_rays(item.lo0, item.hi0);
    test_rays(item.lo1, item.hi1);
  }
  for (std::size_t r = 0; r < n; ++r) {
    next_ray(m.ray_id, m.stamp_static, m.stamp_dynamic);
    if (m.any_dynamic)
      walk(m.dynamic_grid, m.dynamic_prims, m.stamp_dynamic, m.ray_id, ox, oy, z, dir_W[r].x(), dir_W[r].y(), m.best[r], 1,
           stats_.fallback_tests);
    finish(m.best[r], m.static_prims, m.dynamic_prims, out[r]);
  }
  stats_.rays += n;
}

}  // namespace fuselab
