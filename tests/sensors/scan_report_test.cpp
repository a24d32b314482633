// scan_json has exactly docs/formats.md's `scan --json` shape; scan_table lists every reading.
#include "sensors/scan_report.h"

#include <gtest/gtest.h>

namespace fuselab {
namespace {

TEST(ScanReport, JsonHasTheDesignShape) {
  LaserScan l;
  l.origin_W = {1.5, -2.0, 0.25};
  l.bearing_rad = {-0.5, 0.0, 0.5};
  l.range_m = {1.0, 2.0, 8.0};
  l.intensity = {0.0, 2.0, 0.0};
  l.hit_model = {0, 1, -1};
  FiducialDetection f;
  f.id = 3;
  f.range_m = 2.0;
  f.bearing_rad = 0.0;
  SonarScan s;
  s.range_m = {0.5, 5.0};
  const nlohmann::json j = scan_json(l, {f}, s);
  const auto expected = nlohmann::json::parse(R"({
    "laser": {"origin": {"x_m": 1.5, "y_m": -2.0, "yaw_rad": 0.25},
              "bearing_rad": [-0.5, 0.0, 0.5], "range_m": [1.0, 2.0, 8.0], "intensity": [0.0, 2.0, 0.0]},
    "fiducials": [{"id": 3, "range_m": 2.0, "bearing_rad": 0.0}],
    "sonar": [{"index": 0, "range_m": 0.5}, {"index": 1, "range_m": 5.0}]})");
  EXPECT_EQ(j, expected) << j.dump(2);
  // empty lists stay lists
  const nlohmann::json e = scan_json(LaserScan{}, {}, SonarScan{});
  EXPECT_TRUE(e["fiducials"].is_array());
  EXPECT_TRUE(e["sonar"].is_array());
  EXPECT_TRUE(e["laser"]["range_m"].is_array());
}

TEST(ScanReport, TableListsEveryReading) {
  LaserScan l;
  l.bearing_rad = {-0.5, 0.5};
  l.range_m = {1.234, 8.0};
  l.intensity = {0.0, 0.0};
  l.hit_model = {2, -1};
  SonarScan s;
  s.range_m = {0.75};
  const std::string t = scan_table(l, {}, s);
  EXPECT_NE(t.find("1.234"), std::string::npos);
  EXPECT_NE(t.find("-28.65"), std::string::npos);  // −0.5 rad in degrees
  EXPECT_NE(t.find("fiducials: 0"), std::string::npos);
  EXPECT_NE(t.find("0.750"), std::string::npos);
}

}  // namespace
}  // namespace fuselab
