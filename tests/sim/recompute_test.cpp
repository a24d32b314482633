// learn --recompute: behavior vectors rebuilt from the kept perception equal the recorded ones bit for bit.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>

#include "behaviors/behavior_factory.h"
#include "core/files.h"
#include "learning/recording.h"
#include "sim/recompute.h"
#include "sim/simulation.h"
#include "world/sdf_loader.h"

namespace fuselab {
namespace {

TEST(Recompute, RebuildsTheRecordedVectorsExactly) {
  const std::string src = FUSELAB_SOURCE_DIR;
  const WorldDesc w = load_sdf_world(src + "/worlds/scenario1.sdf");
  const RobotModel m = load_urdf(src + "/models/pioneer3dx/pioneer3dx.urdf");
  const RobotConfig c = load_robot_config(src + "/config/pioneer3dx.yaml");
  Simulation sim(w, m, c, Pose2{-1.0, -3.0, 0.0}, 5);  // drives into the narrow corridor
  sim.add_behavior(make_behavior("avoid", YAML::Node(), "test"), 1.0);
  sim.add_behavior(make_behavior("wander", YAML::Node(), "test"), 1.0);
  sim.command_fixed(0.3, 0.05);
  sim.enable_recording();
  sim.enable_perception_log();
  for (int i = 0; i < 60; ++i) sim.step();
  const auto dir = std::filesystem::temp_directory_path() / ("fuselab_recompute_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  write_file_atomic(dir / "recording.csv", sim.recording()->text());
  write_file_atomic(dir / "perception.csv", sim.perception_csv());
  write_file_atomic(dir / "perception.json", sim.perception_json().dump());
  const Recording rec = read_recording((dir / "recording.csv").string(), {"avoid", "wander"});
  const auto again = recompute_records(rec, (dir / "perception.csv").string(), {"avoid", "wander"}, YAML::Node(), "test");
  ASSERT_EQ(again.size(), rec.records.size());
  int nonzero = 0;
  for (std::size_t i = 0; i < again.size(); ++i) {
    for (int k = 0; k < 2; ++k) {
      ASSERT_EQ(again[i].vectors_R[k].x, rec.records[i].vectors_R[k].x) << "row " << i;
      ASSERT_EQ(again[i].vectors_R[k].y, rec.records[i].vectors_R[k].y) << "row " << i;
    }
    nonzero += rec.records[i].vectors_R[0].norm() > 0 ? 1 : 0;
  }
  EXPECT_GT(nonzero, 10);  // the corridor walls were within the avoid horizon
  // another horizon gives other vectors
  YAML::Node cfg = YAML::Load("avoid: {horizon_m: 1.0}");
  const auto other = recompute_records(rec, (dir / "perception.csv").string(), {"avoid", "wander"}, cfg, "test");
  int differ = 0;
  for (std::size_t i = 0; i < other.size(); ++i) differ += other[i].vectors_R[0].x != rec.records[i].vectors_R[0].x;
  EXPECT_GT(differ, 10);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace fuselab
