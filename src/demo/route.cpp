#include "demo/route.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/format.h"
#include "core/yaml.h"

namespace fuselab {
namespace {
constexpr double kMinSegment_m = 1e-3;
}  // namespace

Route Route::from_yaml(const YAML::Node& node, const std::string& file, const std::string& where) {
  Route r;
  YamlMap m(node, file, where);
  m.get("arrival_radius_m", r.arrival_radius_m, 1e-3, 1e3);
  if (!m.has("waypoints")) throw m.error("waypoints", "missing: give at least one [x_m, y_m]");
  const YAML::Node wps = m.node("waypoints");
  if (!wps.IsSequence() || wps.size() == 0) throw m.error("waypoints", "expected a list of [x_m, y_m] pairs");
  for (std::size_t i = 0; i < wps.size(); ++i) {
    const YAML::Node w = wps[i];
    const std::string f = m.field("waypoints") + "[" + std::to_string(i) + "]";
    double xy[2];
    if (!w.IsSequence() || w.size() != 2) throw InputError(file, yaml_line(w), f + ": expected [x_m, y_m]");
    for (std::size_t k = 0; k < 2; ++k) {
      if (!w[k].IsScalar() || !parse_double(w[k].Scalar(), xy[k]))
        throw InputError(file, yaml_line(w[k]), f + ": expected a finite number, got '" +
                                                    (w[k].IsScalar() ? w[k].Scalar() : std::string("a list")) + "'");
    }
    const Vec2 p{xy[0], xy[1]};
    if (!r.waypoints_W.empty() && (p - r.waypoints_W.back()).norm() < kMinSegment_m)
      throw InputError(file, yaml_line(w), f + ": repeats the previous waypoint");
    r.waypoints_W.push_back(p);
  }
  m.finish();
  r.validate();
  return r;
}

void Route::validate() const {
  if (waypoints_W.empty()) throw InputError("route.waypoints: the route needs at least one waypoint");
  for (std::size_t i = 0; i < waypoints_W.size(); ++i) {
    const Vec2 p = waypoints_W[i];
    const std::string f = "route.waypoints[" + std::to_string(i) + "]";
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) throw InputError(f + ": not a finite position");
    if (i > 0 && (p - waypoints_W[i - 1]).norm() < kMinSegment_m) throw InputError(f + ": repeats the previous waypoint");
  }
  if (!(arrival_radius_m > 0.0) || !std::isfinite(arrival_radius_m))
    throw InputError("route.arrival_radius_m: must be > 0, got " + format_double(arrival_radius_m));
}

double distance_to_segment(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squared_norm();
  if (len2 == 0.0) return (p - a).norm();
  double t = dot(p - a, ab) / len2;
  t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
  return (p - (a + ab * t)).norm();
}

double distance_to_polyline(Vec2 p, const std::vector<Vec2>& points) {
  if (points.empty()) return std::numeric_limits<double>::infinity();
  if (points.size() == 1) return (p - points[0]).norm();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < points.size(); ++i) best = std::min(best, distance_to_segment(p, points[i], points[i + 1]));
  return best;
}

}  // namespace fuselab
