// Camera identification mode: a fiducial gets an id only after the PTZ camera has read its bands.
#include <gtest/gtest.h>

#include <filesystem>
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "core/files.h"
#include "core/yaml.h"
#include "sim/robot_config.h"
#include "sim/simulation.h"
#include "world/sdf_loader.h"

namespace fuselab {
namespace {

RobotConfig camera_config() {
  RobotConfig c = load_robot_config(std::string(FUSELAB_SOURCE_DIR) + "/config/pioneer3dx.yaml");
  c.identification.camera = true;
  return c;
}

TEST(CameraMode, TheGoalIsIdentifiedByItsBandsAfterTheHeadTurns) {
  const WorldDesc w = load_sdf_world(std::string(FUSELAB_SOURCE_DIR) + "/worlds/scenario2.sdf");
  const RobotModel m = load_urdf(std::string(FUSELAB_SOURCE_DIR) + "/models/pioneer3dx/pioneer3dx.urdf");
  // goal fiducial id 1 at (6, 0); the robot 3 m west of it, turned 30° away (the beacon at −30° bearing... +30°)
  Simulation sim(w, m, camera_config(), Pose2{3.0, 0.0, -0.5235987755982988}, 3);
  sim.command_fixed(0.0, 0.0);
  bool seen_unidentified = false;
  int identified_at = -1;
  for (int tick = 0; tick < 100 && identified_at < 0; ++tick) {
    sim.step();
    if (std::getenv("FUSELAB_DEBUG"))
      std::printf("t %.1f state %d pan %.3f tilt %.3f zoom %.2f reading ok %d id %d reason %s\n", sim.time_s(),
                  static_cast<int>(sim.camera_identifier()->state()), sim.ptz()->pan_rad(), sim.ptz()->tilt_rad(),
                  sim.ptz()->zoom(), sim.camera_identifier()->last_reading().ok, sim.camera_identifier()->last_reading().id,
                  sim.camera_identifier()->last_reading().reason.c_str());
    for (const auto& d : sim.perception().fiducials) {
      if (d.id < 0) seen_unidentified = true;
      if (d.id >= 0) {
        EXPECT_EQ(d.id, 1);
        EXPECT_TRUE(d.id_from_camera);
        identified_at = tick;
      }
    }
  }
  EXPECT_TRUE(seen_unidentified);  // the laser saw it before the camera read it
  ASSERT_GE(identified_at, 0) << "never identified";
  EXPECT_EQ(sim.identified_beacons(), 1u);
  // the head turned towards the beacon: bearing +30° in R, and never past its limits
  EXPECT_GT(sim.ptz()->pan_rad(), 0.3);
  EXPECT_LT(sim.ptz()->pan_rad(), 0.75);
}

}  // namespace
}  // namespace fuselab
