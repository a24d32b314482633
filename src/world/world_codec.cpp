#include "world/world_codec.h"

#include "world/world_check.h"

#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace fuselab {
namespace {

class Writer {
 public:
  void u64(std::uint64_t v) { raw(&v, sizeof v); }
  void i32(std::int32_t v) { raw(&v, sizeof v); }
  void f64(double v) { raw(&v, sizeof v); }  // the bits, not a decimal rendering
  void f32(float v) { raw(&v, sizeof v); }
  void str(const std::string& s) { append_framed(out_, s); }
  template <typename M>
  void matrix(const M& m) {
    for (Eigen::Index i = 0; i < m.size(); ++i) f64(m.data()[i]);
  }
  std::string take() { return std::move(out_); }

 private:
  void raw(const void* p, std::size_t n) { out_.append(static_cast<const char*>(p), n); }
  std::string out_;
};

class Reader {
 public:
  explicit Reader(const std::string& in) : in_(in) {}
  std::uint64_t u64() { return get<std::uint64_t>(); }
  std::int32_t i32() { return get<std::int32_t>(); }
  double f64() { return get<double>(); }
  float f32() { return get<float>(); }
  std::string str() {
    std::string s;
    if (!read_framed(in_, at_, s)) throw std::runtime_error("world bytes cut short");
    return s;
  }
  /// A count of elements that take at least `min_bytes` each: more than the bytes left is corrupt.
  std::size_t count(std::size_t min_bytes) {
    const std::uint64_t n = u64();
    if (n > (in_.size() - at_) / min_bytes) throw std::runtime_error("world bytes cut short");
    return static_cast<std::size_t>(n);
  }
  template <typename M>
  void matrix(M& m) {
    for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = f64();
  }
  void finish() const {
    if (at_ != in_.size()) throw std::runtime_error("world bytes have bytes left over");
  }

 private:
  template <typename T>
  T get() {
    if (sizeof(T) > in_.size() - at_) throw std::runtime_error("world bytes cut short");
    T v;
    std::memcpy(&v, in_.data() + at_, sizeof v);
    at_ += sizeof v;
    return v;
  }
  const std::string& in_;
  std::size_t at_ = 0;
};

void put(Writer& w, const Geometry& g) {
  w.i32(static_cast<std::int32_t>(g.type));
  w.matrix(g.box_size);
  w.f64(g.radius);
  w.f64(g.length);
  w.matrix(g.plane_normal);
  w.matrix(g.plane_size);
  w.str(g.mesh_path);
  w.matrix(g.mesh_scale);
}

Geometry get_geometry(Reader& r) {
  Geometry g;
  const std::int32_t type = r.i32();
  if (type < static_cast<std::int32_t>(GeometryType::kBox) || type > static_cast<std::int32_t>(GeometryType::kMesh))
    throw std::runtime_error("world bytes hold an unknown geometry type " + std::to_string(type));
  g.type = static_cast<GeometryType>(type);
  r.matrix(g.box_size);
  g.radius = r.f64();
  g.length = r.f64();
  r.matrix(g.plane_normal);
  r.matrix(g.plane_size);
  g.mesh_path = r.str();
  r.matrix(g.mesh_scale);
  return g;
}

}  // namespace

void append_framed(std::string& out, const std::string& s) {
  const std::uint64_t n = s.size();
  out.append(reinterpret_cast<const char*>(&n), sizeof n);
  out.append(s);
}

bool read_framed(const std::string& in, std::size_t& at, std::string& s) {
  std::uint64_t n;
  if (in.size() - at < sizeof n) return false;
  std::memcpy(&n, in.data() + at, sizeof n);
  at += sizeof n;
  if (n > in.size() - at) return false;
  s.assign(in, at, n);
  at += n;
  return true;
}

std::string encode_world(const WorldDesc& world) {
  Writer w;
  w.str(world.name);
  w.str(world.file);
  w.u64(world.models.size());
  for (const ModelDesc& m : world.models) {
    w.str(m.name);
    w.i32(m.is_static ? 1 : 0);
    w.matrix(m.X_WM.matrix());
    w.i32(m.fiducial_id ? 1 : 0);
    w.i32(m.fiducial_id.value_or(0));
    w.i32(m.source_line);
    w.u64(m.links.size());
    for (const LinkDesc& l : m.links) {
      w.str(l.name);
      w.matrix(l.X_ML.matrix());
      w.f64(l.mass_kg);
      w.matrix(l.inertia_diag);
      w.matrix(l.X_LI.matrix());
      w.u64(l.collisions.size());
      for (const CollisionDesc& c : l.collisions) {
        w.str(c.name);
        w.matrix(c.X_LC.matrix());
        put(w, c.geometry);
        w.f64(c.laser_retro);
        w.f64(c.friction);
      }
      w.u64(l.visuals.size());
      for (const VisualDesc& v : l.visuals) {
        w.str(v.name);
        w.matrix(v.X_LV.matrix());
        put(w, v.geometry);
        for (float c : v.color) w.f32(c);
      }
    }
  }
  return w.take();
}

WorldDesc decode_world(const std::string& bytes) {
  Reader r(bytes);
  WorldDesc world;
  world.name = r.str();
  world.file = r.str();
  world.models.resize(r.count(8));
  for (ModelDesc& m : world.models) {
    m.name = r.str();
    m.is_static = r.i32() != 0;
    r.matrix(m.X_WM.matrix());
    const bool has_fiducial = r.i32() != 0;
    const std::int32_t id = r.i32();
    if (has_fiducial) m.fiducial_id = id;
    m.source_line = r.i32();
    m.links.resize(r.count(8));
    for (LinkDesc& l : m.links) {
      l.name = r.str();
      r.matrix(l.X_ML.matrix());
      l.mass_kg = r.f64();
      r.matrix(l.inertia_diag);
      r.matrix(l.X_LI.matrix());
      l.collisions.resize(r.count(8));
      for (CollisionDesc& c : l.collisions) {
        c.name = r.str();
        r.matrix(c.X_LC.matrix());
        c.geometry = get_geometry(r);
        c.laser_retro = r.f64();
        c.friction = r.f64();
      }
      l.visuals.resize(r.count(8));
      for (VisualDesc& v : l.visuals) {
        v.name = r.str();
        r.matrix(v.X_LV.matrix());
        v.geometry = get_geometry(r);
        for (float& c : v.color) c = r.f32();
      }
    }
  }
  r.finish();
  check_world_desc(world);  // bytes from elsewhere are outside data like any file
  return world;
}

}  // namespace fuselab
