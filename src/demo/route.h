#pragma once
/// \file A teacher's route: waypoints in the world frame, driven as a polyline, and an arrival radius.
#include <cstddef>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "core/vec2.h"

namespace fuselab {

/// The polyline a teacher drives: through every waypoint in order, stopping at the last one.
/// Put the waypoints on the centre line of the corridors to drive: the teacher follows the lines
/// between them, it does not cut corners.
struct Route {
  std::vector<Vec2> waypoints_W;  ///< positions in the world frame W (unit: m); at least one
  double arrival_radius_m = 0.3;  ///< the route is done once the robot stops this close to the last waypoint (unit: m)

  /// Reads `waypoints: [[x_m, y_m], ...]` and `arrival_radius_m` from a YAML map; strict (unknown keys,
  /// a waypoint that is not two finite numbers, or a repeated waypoint throw with the line).
  static Route from_yaml(const YAML::Node& node, const std::string& file, const std::string& where = "route");
  /// Throws InputError naming the field for an empty route, non-finite waypoints, consecutive
  /// duplicates (closer than 1 mm) or an arrival radius ≤ 0.
  void validate() const;
};

/// Distance from p to the segment [a, b] (unit: m).
double distance_to_segment(Vec2 p, Vec2 a, Vec2 b);
/// Distance from p to the polyline through `points` (a single point: the distance to it) (unit: m).
double distance_to_polyline(Vec2 p, const std::vector<Vec2>& points);

}  // namespace fuselab
