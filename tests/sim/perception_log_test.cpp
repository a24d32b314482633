// PerceptionLog on its own: the exact text of perception.csv's header and rows, and perception.json's
// scan geometry, for hand-made perceptions.
#include "sim/perception_log.h"

#include <gtest/gtest.h>

namespace fuselab {
namespace {

Perception two_rays_two_sonars() {
  Perception p;
  p.time_s = 0.1;
  p.laser.max_range_m = 8.0;
  p.laser.bearing_rad = {-0.5, 0.5};
  p.laser.range_m = {1.5, 8.0};
  p.laser.intensity = {0.0, 1.0};
  p.sonar.max_range_m = 5.0;
  p.sonar.mount_R = {Pose2{0.125, 0.25, 1.5}, Pose2{-0.125, -0.25, -1.5}};
  p.sonar.range_m = {0.25, 5.0};
  FiducialDetection a;
  a.id = 3;
  a.range_m = 1.25;
  a.bearing_rad = -0.5;
  FiducialDetection b;  // unidentified (camera mode)
  b.id = -1;
  b.range_m = 2.0;
  b.bearing_rad = 3e-05;
  p.fiducials = {a, b};
  return p;
}

TEST(PerceptionLog, IsEmptyBeforeTheFirstRow) {
  const PerceptionLog log;
  EXPECT_EQ(log.csv(), "");
}

TEST(PerceptionLog, TheFirstRowWritesTheHeaderSizedByItsPerception) {
  PerceptionLog log;
  log.append(two_rays_two_sonars());
  EXPECT_EQ(log.csv(),
            "t_s,r0,r1,i0,i1,s0,s1,fiducials\n"
            "0.1,1.5,8,0,1,0.25,5,3:1.25:-0.5;-1:2:3e-05\n");
}

TEST(PerceptionLog, LaterRowsAddOneLineEachAndNoFiducialsLeaveTheLastCellEmpty) {
  PerceptionLog log;
  Perception p = two_rays_two_sonars();
  log.append(p);
  p.time_s = 0.2;
  p.laser.range_m = {1.25, 0.0625};
  p.laser.intensity = {1.0, 0.0};
  p.sonar.range_m = {-0.0, 4.5};  // a negative zero is written as 0
  p.fiducials.clear();
  log.append(p);
  p.time_s = 0.30000000000000004;  // 0.1 + 0.2: every digit it takes to read back the same double
  FiducialDetection f;
  f.id = 12;
  f.range_m = 0.75;
  f.bearing_rad = 0.0;
  p.fiducials = {f};
  log.append(p);
  EXPECT_EQ(log.csv(),
            "t_s,r0,r1,i0,i1,s0,s1,fiducials\n"
            "0.1,1.5,8,0,1,0.25,5,3:1.25:-0.5;-1:2:3e-05\n"
            "0.2,1.25,0.0625,1,0,0,4.5,\n"
            "0.30000000000000004,1.25,0.0625,1,0,0,4.5,12:0.75:0\n");
}

TEST(PerceptionLog, NoSonarAndNoLaserGiveOnlyTimeAndFiducials) {
  PerceptionLog log;
  Perception p;
  p.time_s = 2.5;
  log.append(p);
  EXPECT_EQ(log.csv(), "t_s,fiducials\n2.5,\n");
}

TEST(PerceptionLog, GeometryHoldsTheBearingsTheMountsAndTheMaxRanges) {
  const nlohmann::json j = PerceptionLog::geometry(two_rays_two_sonars());
  EXPECT_EQ(j.dump(),
            "{\"laser\":{\"bearing_rad\":[-0.5,0.5],\"max_range_m\":8.0},"
            "\"sonar\":{\"max_range_m\":5.0,\"mount_R\":[[0.125,0.25,1.5],[-0.125,-0.25,-1.5]]}}");
}

}  // namespace
}  // namespace fuselab
