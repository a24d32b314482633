// The scripted demonstrations through Simulation: the scripted teacher drives every demonstration of config/scenario1.yaml
// and config/scenario2.yaml to its end without touching a wall; the learner inside the step loop gives
// exactly what learn() gives on the recording read back from disk; the same seeds give the same bytes,
// other seeds other bytes; and a golden state hash pins the whole model (physics, sensors, teacher).
//
// The routes, starts and teacher settings are read from the experiment files themselves (plain
// yaml-cpp; the experiment loader is a module above sim), so these tests follow the scenarios.
#include <gtest/gtest.h>

#include <ostream>
#include <stdlib.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "behaviors/behavior_factory.h"
#include "core/files.h"
#include "demo/route.h"
#include "demo/scripted_teacher.h"
#include "learning/learn_result.h"
#include "learning/recording.h"
#include "robot/robot_model.h"
#include "sim/robot_config.h"
#include "sim/simulation.h"
#include "world/sdf_loader.h"

namespace fuselab {
namespace {

namespace fs = std::filesystem;
const std::string kSource = FUSELAB_SOURCE_DIR;
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

struct TempDir {
  fs::path path;
  TempDir() {
    std::string t = (fs::temp_directory_path() / "fuselab_demo_XXXXXX").string();
    path = ::mkdtemp(t.data());
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

struct Robot3dx {
  RobotConfig config;
  RobotModel robot;
};
const Robot3dx& pioneer() {
  static const Robot3dx r = [] {
    Robot3dx p;
    p.config = load_robot_config(default_robot_config_path());
    p.robot = load_urdf(resolve_data_path(p.config.urdf).string());
    return p;
  }();
  return r;
}

/// One demonstration of an experiment file: world, behaviors, start, route and teacher.
struct DemoSpec {
  std::string experiment;
  std::string name;
  WorldDesc world;
  std::vector<std::string> behaviors;
  Pose2 start;
  Route route;
  TeacherConfig teacher;
};

DemoSpec demo_spec(const std::string& experiment, const std::string& demo) {
  const std::string file = kSource + "/config/" + experiment + ".yaml";
  const YAML::Node root = YAML::LoadFile(file);
  DemoSpec s;
  s.experiment = experiment;
  s.name = demo;
  s.world = load_sdf_world(kSource + "/" + root["world"].as<std::string>());
  s.behaviors = root["behaviors"].as<std::vector<std::string>>();
  s.teacher = TeacherConfig::from_yaml(root["teacher"], file);
  for (const auto& d : root["demonstrations"]) {
    if (d["name"].as<std::string>() != demo) continue;
    EXPECT_FALSE(d["teacher"]) << "per-demonstration teacher overrides are not handled by this test";
    const auto st = d["start"].as<std::vector<double>>();
    s.start = Pose2{st.at(0), st.at(1), st.at(2) * kDegToRad};
    s.route = Route::from_yaml(d["route"], file);
    return s;
  }
  ADD_FAILURE() << file << ": no demonstration " << demo;
  return s;
}

LearnerConfig learner_config() {
  LearnerConfig lc;
  lc.bootstrap_resamples = 50;  // enough to compare spreads bit for bit, cheap
  lc.seed = 17;
  return lc;
}

/// A demonstration as the experiment runner runs one: the teacher drives, the behaviors predict,
/// the learner learns, every tick recorded. `ticks` > 0 stops after that many control periods.
std::unique_ptr<Simulation> demonstrate(const DemoSpec& s, std::uint64_t sim_seed, std::uint64_t teacher_seed,
                                        int ticks = 0) {
  const Robot3dx& p = pioneer();
  auto sim = std::make_unique<Simulation>(s.world, p.robot, p.config, s.start, sim_seed);
  for (const auto& b : s.behaviors) sim->add_behavior(make_behavior(b, YAML::Node(), "test"), 1.0);
  sim->command_joystick(std::make_unique<ScriptedTeacher>(s.route, s.teacher, p.config.teleop,
                                                          p.config.physics.control_period_s, teacher_seed));
  sim->enable_recording();
  sim->enable_learning(learner_config());
  sim->set_duration(180.0);
  if (ticks > 0) {
    for (int i = 0; i < ticks; ++i) sim->step();
  } else {
    sim->run();
  }
  return sim;
}

struct DemoCase {
  const char* experiment;
  const char* demo;
};

// How gtest names a case in its output (instead of the struct's bytes).
void PrintTo(const DemoCase& c, std::ostream* os) { *os << c.experiment << "/" << c.demo; }

class Demonstrations : public ::testing::TestWithParam<DemoCase> {};

TEST_P(Demonstrations, TeacherReachesTheRouteEndWithoutTouchingAWall) {
  const DemoSpec s = demo_spec(GetParam().experiment, GetParam().demo);
  const auto sim = demonstrate(s, 1, 101);
  const Outcome o = sim->outcome();
  EXPECT_EQ(sim->end_reason(), EndReason::kSourceFinished)
      << "the teacher did not arrive; final " << o.final_pose.x << ", " << o.final_pose.y << " at " << o.duration_s << " s";
  EXPECT_EQ(o.collisions, 0);
  EXPECT_GT(o.min_clearance_m, 0.0);
  // it ended where the route ends
  const Vec2 end = s.route.waypoints_W.back();
  EXPECT_LE(std::hypot(o.final_pose.x - end.x, o.final_pose.y - end.y), s.route.arrival_radius_m);
  EXPECT_GT(sim->recording()->rows(), 100u);
}

INSTANTIATE_TEST_SUITE_P(Scenarios, Demonstrations,
                         ::testing::Values(DemoCase{"scenario1", "narrow"}, DemoCase{"scenario1", "medium"},
                                           DemoCase{"scenario1", "wide"}, DemoCase{"scenario2", "traverse"},
                                           DemoCase{"scenario2", "avoid"}),
                         [](const ::testing::TestParamInfo<DemoCase>& i) {
                           return std::string(i.param.experiment) + "_" + i.param.demo;
                         });

void expect_identical(const LearnResult& online, const LearnResult& offline) {
  ASSERT_EQ(online.weights.size(), offline.weights.size());
  for (std::size_t k = 0; k < online.weights.size(); ++k) {
    EXPECT_EQ(online.weights[k], offline.weights[k]) << method_name(online.method) << " weight " << k;
    // NaN-safe bit equality of the spreads
    EXPECT_EQ(std::isnan(online.spread[k]), std::isnan(offline.spread[k]));
    if (!std::isnan(online.spread[k])) {
      EXPECT_EQ(online.spread[k], offline.spread[k]) << method_name(online.method);
    }
  }
  EXPECT_EQ(online.used_records, offline.used_records);
  EXPECT_EQ(online.dropped_records, offline.dropped_records);
  EXPECT_EQ(online.dropped_by_reason, offline.dropped_by_reason);
  EXPECT_EQ(online.objective.has_value(), offline.objective.has_value());
  if (online.objective && offline.objective) {
    EXPECT_EQ(*online.objective, *offline.objective);
  }
}

TEST(OnlineLearning, EqualsLearnOnTheRecordingReadBackBitForBit) {
  for (const DemoCase c : {DemoCase{"scenario1", "medium"}, DemoCase{"scenario2", "traverse"}}) {
    SCOPED_TRACE(std::string(c.experiment) + " " + c.demo);
    const DemoSpec s = demo_spec(c.experiment, c.demo);
    const auto sim = demonstrate(s, 3, 303);
    TempDir tmp;
    const std::string path = (tmp.path / "recording.csv").string();
    sim->recording()->write(path);
    const Recording rec = read_recording(path, s.behaviors);
    ASSERT_EQ(rec.records.size(), sim->learner()->size());
    for (Method m : {Method::kPaper, Method::kMedian, Method::kLsq}) {
      const LearnResult online = sim->learner()->finish(m);
      const LearnResult offline = learn(m, s.behaviors, rec.records, learner_config());
      EXPECT_GT(online.used_records, 0u);
      expect_identical(online, offline);
    }
    // and the paper's running estimate, updated every tick, is the mean learn() computes
    ASSERT_TRUE(sim->learner()->paper_estimate().has_value());
    EXPECT_EQ(*sim->learner()->paper_estimate(),
              learn(Method::kPaper, s.behaviors, rec.records, learner_config()).weights[1]);
  }
}

TEST(Determinism, SameSeedSameRecordingBytesOtherSeedOtherBytes) {
  const DemoSpec s = demo_spec("scenario1", "narrow");
  const int ticks = 150;  // 15 s: into the corridor
  const auto a = demonstrate(s, 5, 505, ticks);
  const auto b = demonstrate(s, 5, 505, ticks);
  EXPECT_EQ(a->recording()->text(), b->recording()->text());
  EXPECT_EQ(a->joystick_log()->to_csv(), b->joystick_log()->to_csv());
  EXPECT_EQ(a->state_hash(), b->state_hash());
  // another simulation seed (laser noise, odometry) with the same teacher seed
  const auto c = demonstrate(s, 6, 505, ticks);
  EXPECT_NE(a->recording()->text(), c->recording()->text());
  // another teacher seed (stick noise, style jitter) with the same simulation seed
  const auto d = demonstrate(s, 5, 506, ticks);
  EXPECT_NE(a->recording()->text(), d->recording()->text());
  EXPECT_NE(a->joystick_log()->to_csv(), d->joystick_log()->to_csv());
}

TEST(Determinism, GoldenStateHashOfAShortDemonstration) {
  // Simulation::state_hash() hashes poses, velocities and time rounded to 1e-9, so it is immune to
  // last-bit noise yet changes with any real change of the model: Bullet's settings, the URDF, the
  // drive, the sensors, the behaviors, the teacher or the step loop. A change that is meant to alter
  // the model must update this constant in the same commit, and say so in the commit message.
  const DemoSpec s = demo_spec("scenario1", "medium");
  const auto sim = demonstrate(s, 1, 7, 80);  // 8 s of the medium demonstration
  EXPECT_EQ(sim->state_hash(), 0x3dde9c90797fa1bfull) << "state hash 0x" << std::hex << sim->state_hash();
}

}  // namespace
}  // namespace fuselab
