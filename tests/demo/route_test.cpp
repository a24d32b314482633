// Routes: YAML reading with lines, and the polyline distances the teacher and its tests use.
#include "demo/route.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "core/yaml.h"
#include "support/expect_input_error.h"

namespace fuselab {
namespace {

TEST(Route, ReadsWaypointsFromYaml) {
  const Route r = Route::from_yaml(
      load_yaml_string("waypoints: [[0, 0], [4.5, 0], [4.5, -2]]\narrival_radius_m: 0.25\n", "e.yaml"), "e.yaml");
  ASSERT_EQ(r.waypoints_W.size(), 3u);
  EXPECT_EQ(r.waypoints_W[1], Vec2(4.5, 0.0));
  EXPECT_EQ(r.waypoints_W[2], Vec2(4.5, -2.0));
  EXPECT_EQ(r.arrival_radius_m, 0.25);
  const Route d = Route::from_yaml(load_yaml_string("waypoints:\n  - [1, 2]\n", "e.yaml"), "e.yaml");
  EXPECT_EQ(d.arrival_radius_m, 0.3);
}

void expect_error(const std::string& yaml, int line, const std::string& fragment) {
  EXPECT_INPUT_ERROR(Route::from_yaml(load_yaml_string(yaml, "e.yaml"), "e.yaml", "demos[0].route"), "e.yaml", line, fragment)
      << yaml;
}

TEST(Route, RejectsBadRoutesWithTheLine) {
  expect_error("waypoints:\n  - [0, 0]\n  - [1]\n", 3, "demos[0].route.waypoints[1]: expected [x_m, y_m]");
  expect_error("waypoints:\n  - [0, 0]\n  - [1, .nan]\n", 3, "expected a finite number");
  expect_error("waypoints:\n  - [0, 0]\n  - [0, 0]\n", 3, "repeats the previous waypoint");
  expect_error("waypoints: []\n", 1, "expected a list of [x_m, y_m] pairs");
  expect_error("arrival_radius_m: 0.3\n", 1, "waypoints: missing");
  expect_error("waypoints: [[0, 0]]\narrival_radius_m: -1\n", 2, "arrival_radius_m");
  expect_error("waypoints: [[0, 0]]\nradius: 1\n", 2, "unknown key 'demos[0].route.radius'");
}

TEST(Route, PolylineDistances) {
  const std::vector<Vec2> l{{0.0, 0.0}, {4.0, 0.0}, {4.0, 3.0}};
  EXPECT_DOUBLE_EQ(distance_to_polyline({2.0, 0.5}, l), 0.5);
  EXPECT_DOUBLE_EQ(distance_to_polyline({4.3, 1.0}, l), 0.3);
  EXPECT_DOUBLE_EQ(distance_to_polyline({-3.0, 4.0}, l), 5.0);  // beyond the start: to the end point
  EXPECT_DOUBLE_EQ(distance_to_polyline({3.0, 1.0}, l), 1.0);   // inside the corner: to either leg
  EXPECT_DOUBLE_EQ(distance_to_polyline({5.0, -1.0}, l), std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(distance_to_polyline({1.0, 1.0}, {{0.0, 0.0}}), std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(distance_to_segment({0.5, 2.0}, {0.0, 0.0}, {0.0, 0.0}), std::hypot(0.5, 2.0));
}

}  // namespace
}  // namespace fuselab
