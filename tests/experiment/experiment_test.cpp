// The experiment files: the paper's two scenarios load with what config/scenario{1,2}.yaml say, and a
// table of bad experiments each throws InputError naming the file and the line of the fault.
#include <gtest/gtest.h>

#include <ostream>
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "experiment/experiment.h"
#include "experiment/runner.h"

namespace fuselab {
namespace {

namespace fs = std::filesystem;
const std::string kSource = FUSELAB_SOURCE_DIR;
constexpr double kPi = 3.14159265358979323846;

struct TempDir {
  fs::path path;
  TempDir() {
    std::string t = (fs::temp_directory_path() / "fuselab_experiment_XXXXXX").string();
    path = ::mkdtemp(t.data());
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

TEST(LoadExperiment, Scenario1) {
  const Experiment e = load_experiment(kSource + "/config/scenario1.yaml");
  EXPECT_EQ(e.name, "scenario1");
  EXPECT_TRUE(fs::equivalent(e.world, kSource + "/worlds/scenario1.sdf"));
  EXPECT_EQ(e.validation_world, e.world);
  EXPECT_EQ(e.seed, 1u);
  EXPECT_EQ(e.repetitions, 3);
  EXPECT_EQ(e.behaviors, (std::vector<std::string>{"avoid", "wander"}));
  EXPECT_EQ(e.methods, (std::vector<std::string>{"paper", "median", "lsq", "knee"}));
  EXPECT_EQ(e.default_method, "knee");
  EXPECT_EQ(e.learning.outlier_bound, 1000.0);
  EXPECT_EQ(e.learning.bootstrap_resamples, 200);
  EXPECT_EQ(e.validation_duration_s, 60.0);
  ASSERT_EQ(e.demonstrations.size(), 3u);
  const char* demos[] = {"narrow", "medium", "wide"};
  for (int i = 0; i < 3; ++i) {
    const Demonstration& d = e.demonstrations[i];
    EXPECT_EQ(d.name, demos[i]);
    EXPECT_EQ(d.start.x, -3.0);
    EXPECT_EQ(d.start.y, 0.0);
    EXPECT_EQ(d.start.yaw, 0.0);
    EXPECT_EQ(d.route.arrival_radius_m, 0.35);
    EXPECT_EQ(d.teacher.delay_s, 0.2);
    EXPECT_EQ(d.teacher.style.cruise_speed_mps, 0.3);
  }
  // the narrow route runs down the narrow corridor's centre line (y = −3)
  ASSERT_EQ(e.demonstrations[0].route.waypoints_W.size(), 3u);
  EXPECT_EQ(e.demonstrations[0].route.waypoints_W[1].x, 5.5);
  EXPECT_EQ(e.demonstrations[0].route.waypoints_W[1].y, -3.0);
  ASSERT_EQ(e.validation.size(), 3u);
  const double ys[] = {-3.0, 0.0, 3.0};
  for (int i = 0; i < 3; ++i) {
    const ValidationStart& v = e.validation[i];
    EXPECT_EQ(v.name, demos[i]);
    EXPECT_EQ(v.judge, Judge::kCorridor);
    EXPECT_EQ(v.start.x, 0.6);
    EXPECT_EQ(v.start.y, ys[i]);
    EXPECT_EQ(v.exit[0], 5.3);
    EXPECT_EQ(v.back_out[1], -0.2);
  }
  // the paper's pattern: trained on a corridor, traverse it and every wider one, refuse narrower ones
  EXPECT_EQ(e.validation[0].expected("narrow"), "traversed");
  EXPECT_EQ(e.validation[0].expected("medium"), "refused");
  EXPECT_EQ(e.validation[0].expected("wide"), "refused");
  EXPECT_EQ(e.validation[1].expected("narrow"), "traversed");
  EXPECT_EQ(e.validation[1].expected("medium"), "traversed");
  EXPECT_EQ(e.validation[1].expected("wide"), "refused");
  for (const char* d : demos) EXPECT_EQ(e.validation[2].expected(d), "traversed");
  EXPECT_EQ(e.validation[2].expected("nonexistent"), "");
}

TEST(LoadExperiment, Scenario2) {
  const Experiment e = load_experiment(kSource + "/config/scenario2.yaml");
  EXPECT_EQ(e.name, "scenario2");
  EXPECT_TRUE(fs::equivalent(e.world, kSource + "/worlds/scenario2.sdf"));
  EXPECT_EQ(e.seed, 2u);
  EXPECT_EQ(e.repetitions, 3);
  EXPECT_EQ(e.behaviors, (std::vector<std::string>{"avoid", "attract"}));
  EXPECT_EQ(e.default_method, "knee");
  ASSERT_EQ(e.demonstrations.size(), 2u);
  EXPECT_EQ(e.demonstrations[0].name, "traverse");
  EXPECT_EQ(e.demonstrations[1].name, "avoid");
  EXPECT_EQ(e.demonstrations[1].route.waypoints_W.size(), 4u);
  ASSERT_EQ(e.validation.size(), 2u);
  const ValidationStart& gap = e.validation[0];
  EXPECT_EQ(gap.name, "gap");
  EXPECT_EQ(gap.judge, Judge::kGoal);
  EXPECT_EQ(gap.start.x, -1.2);
  EXPECT_EQ(gap.goal[0], 6.0);
  EXPECT_EQ(gap.goal[1], 0.0);
  EXPECT_EQ(gap.goal[2], 1.0);
  EXPECT_EQ(gap.expected("traverse"), "reached_goal");
  EXPECT_EQ(gap.expected("avoid"), "stopped");
  const ValidationStart& open = e.validation[1];
  EXPECT_EQ(open.name, "open");
  EXPECT_EQ(open.start.x, 5.0);
  EXPECT_EQ(open.start.y, 3.5);
  EXPECT_NEAR(open.start.yaw, -75.0 * kPi / 180.0, 1e-15);
  EXPECT_EQ(open.expected("traverse"), "reached_goal");
  EXPECT_EQ(open.expected("avoid"), "reached_goal");
}

TEST(LoadExperimentInputs, LoadsBothScenariosWorldsAndRobot) {
  for (const char* s : {"scenario1", "scenario2"}) {
    const LoadedExperiment x = load_experiment_inputs(kSource + "/config/" + s + ".yaml");
    EXPECT_FALSE(x.world.models.empty()) << s;
    EXPECT_EQ(x.robot_config.sensors.laser.samples, 181) << s;
    EXPECT_EQ(x.files.size(), 4u) << s;  // experiment, world, robot config, URDF
  }
}

// A valid experiment, one line per entry so that every case below names its line.
std::vector<std::string> base_lines() {
  return {
      "name: t",                                                                         // 1
      "world: " + kSource + "/worlds/scenario1.sdf",                                     // 2
      "seed: 1",                                                                         // 3
      "repetitions: 2",                                                                  // 4
      "behaviors: [avoid, wander]",                                                      // 5
      "methods: [paper, median]",                                                        // 6
      "default_method: median",                                                          // 7
      "demonstrations:",                                                                 // 8
      "  - name: narrow",                                                                // 9
      "    start: [-3.0, 0.0, 0]",                                                       // 10
      "    route: {waypoints: [[-1.5, -3.0], [5.5, -3.0]], arrival_radius_m: 0.35}",     // 11
      "validation:",                                                                     // 12
      "  max_duration_s: 30",                                                            // 13
      "  starts:",                                                                       // 14
      "    - name: narrow",                                                              // 15
      "      start: [0.6, -3.0, 0]",                                                     // 16
      "      judge: corridor",                                                           // 17
      "      exit: [5.3, 9.0, -4.1, 4.1]",                                               // 18
      "      expect: {narrow: traversed}",                                               // 19
  };
}

std::string write_experiment(const fs::path& dir, const std::string& name, const std::vector<std::string>& lines) {
  const fs::path p = dir / (name + ".yaml");
  std::ofstream out(p);
  for (const auto& l : lines) out << l << "\n";
  return p.string();
}

TEST(LoadExperiment, TheBaseOfTheBadCasesIsValid) {
  TempDir tmp;
  const std::string f = write_experiment(tmp.path, "base", base_lines());
  const Experiment e = load_experiment(f);
  EXPECT_EQ(e.repetitions, 2);
  EXPECT_EQ(e.validation_duration_s, 30.0);
  EXPECT_NO_THROW(load_experiment_inputs(f));
}

struct BadCase {
  const char* name;
  int line;             ///< 1-based line of base_lines() to replace (0: none)
  const char* text;     ///< its replacement ("" removes the line)
  int expected_line;    ///< the line the error must name
  const char* message;  ///< a word the message must contain
  bool via_inputs;      ///< only load_experiment_inputs (which loads the world) can tell
};

// How gtest names a case in its output (instead of the struct's bytes).
void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class BadExperiment : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadExperiment, ThrowsInputErrorWithFileAndLine) {
  const BadCase c = GetParam();
  std::vector<std::string> lines = base_lines();
  if (c.line > 0) {
    if (std::string(c.text).empty())
      lines.erase(lines.begin() + (c.line - 1));
    else
      lines[c.line - 1] = c.text;
  }
  TempDir tmp;
  const std::string f = write_experiment(tmp.path, c.name, lines);
  if (!c.via_inputs) {
    try {
      load_experiment(f);
      ADD_FAILURE() << c.name << ": no error";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), f);
      EXPECT_EQ(e.line(), c.expected_line) << e.what();
      EXPECT_NE(e.message().find(c.message), std::string::npos) << e.what();
    }
  } else {
    EXPECT_NO_THROW(load_experiment(f));  // the file alone is well formed
  }
  try {
    load_experiment_inputs(f);
    ADD_FAILURE() << c.name << ": no error from load_experiment_inputs";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), f);
    EXPECT_EQ(e.line(), c.expected_line) << e.what();
    EXPECT_NE(e.message().find(c.message), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Table, BadExperiment,
    ::testing::Values(
        BadCase{"unknown_top_key", 3, "sed: 1", 3, "sed", false},
        BadCase{"unknown_nested_key", 17, "      jugde: corridor", 17, "jugde", false},
        BadCase{"missing_world", 2, "", 1, "world", false},
        BadCase{"world_not_found", 2, "world: no_such_world.sdf", 2, "no_such_world.sdf", false},
        BadCase{"zero_repetitions", 4, "repetitions: 0", 4, "repetitions", false},
        BadCase{"unknown_behavior", 5, "behaviors: [avoid, wonder]", 5, "wonder", false},
        BadCase{"behavior_twice", 5, "behaviors: [avoid, avoid]", 5, "twice", false},
        BadCase{"unknown_method", 6, "methods: [paper, mode]", 6, "mode", false},
        BadCase{"expect_unknown_demo", 19, "      expect: {narow: traversed}", 19, "narow", false},
        BadCase{"expect_unknown_outcome", 19, "      expect: {narrow: reached_goal}", 19, "reached_goal", false},
        BadCase{"waypoint_outside_world", 11, "    route: {waypoints: [[-1.5, -3.0], [50.0, -3.0]], arrival_radius_m: 0.35}",
                9, "waypoint", true},
        BadCase{"start_outside_world", 10, "    start: [-30.0, 0.0, 0]", 9, "start", true},
        BadCase{"validation_start_outside_world", 16, "      start: [0.6, -30.0, 0]", 15, "outside", true}),
    [](const ::testing::TestParamInfo<BadCase>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace fuselab
