// The experiment files: the paper's two scenarios load with what config/scenario{1,2}.yaml say, and a
// table of bad experiments each throws InputError naming the file and the line of the fault.
#include <gtest/gtest.h>

#include <ostream>
#include <stdlib.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "experiment/experiment.h"
#include "experiment/runner.h"
#include "support/expect_input_error.h"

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
  EXPECT_EQ(method_names(e.methods), (std::vector<std::string>{"paper", "median", "lsq", "knee"}));
  EXPECT_STREQ(method_name(e.default_method), "knee");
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
    EXPECT_EQ(v.exit.x_min, 5.3);
    EXPECT_EQ(v.back_out->x_max, -0.2);
  }
  // the paper's pattern: trained on a corridor, traverse it and every wider one, refuse narrower ones
  EXPECT_EQ(outcome_name(e.validation[0].expected("narrow")), "traversed");
  EXPECT_EQ(outcome_name(e.validation[0].expected("medium")), "refused");
  EXPECT_EQ(outcome_name(e.validation[0].expected("wide")), "refused");
  EXPECT_EQ(outcome_name(e.validation[1].expected("narrow")), "traversed");
  EXPECT_EQ(outcome_name(e.validation[1].expected("medium")), "traversed");
  EXPECT_EQ(outcome_name(e.validation[1].expected("wide")), "refused");
  for (const char* d : demos) EXPECT_EQ(outcome_name(e.validation[2].expected(d)), "traversed");
  EXPECT_EQ(outcome_name(e.validation[2].expected("nonexistent")), "");
}

TEST(LoadExperiment, Scenario2) {
  const Experiment e = load_experiment(kSource + "/config/scenario2.yaml");
  EXPECT_EQ(e.name, "scenario2");
  EXPECT_TRUE(fs::equivalent(e.world, kSource + "/worlds/scenario2.sdf"));
  EXPECT_EQ(e.seed, 2u);
  EXPECT_EQ(e.repetitions, 3);
  EXPECT_EQ(e.behaviors, (std::vector<std::string>{"avoid", "attract"}));
  EXPECT_STREQ(method_name(e.default_method), "knee");
  ASSERT_EQ(e.demonstrations.size(), 2u);
  EXPECT_EQ(e.demonstrations[0].name, "traverse");
  EXPECT_EQ(e.demonstrations[1].name, "avoid");
  EXPECT_EQ(e.demonstrations[1].route.waypoints_W.size(), 4u);
  ASSERT_EQ(e.validation.size(), 2u);
  const ValidationStart& gap = e.validation[0];
  EXPECT_EQ(gap.name, "gap");
  EXPECT_EQ(gap.judge, Judge::kGoal);
  EXPECT_EQ(gap.start.x, -1.2);
  EXPECT_EQ(gap.goal.xy_W.x, 6.0);
  EXPECT_EQ(gap.goal.xy_W.y, 0.0);
  EXPECT_EQ(gap.goal.radius_m, 1.0);
  EXPECT_EQ(outcome_name(gap.expected("traverse")), "reached_goal");
  EXPECT_EQ(outcome_name(gap.expected("avoid")), "stopped");
  const ValidationStart& open = e.validation[1];
  EXPECT_EQ(open.name, "open");
  EXPECT_EQ(open.start.x, 5.0);
  EXPECT_EQ(open.start.y, 3.5);
  EXPECT_NEAR(open.start.yaw, -75.0 * kPi / 180.0, 1e-15);
  EXPECT_EQ(outcome_name(open.expected("traverse")), "reached_goal");
  EXPECT_EQ(outcome_name(open.expected("avoid")), "reached_goal");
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
    EXPECT_INPUT_ERROR(load_experiment(f), f, c.expected_line, c.message) << c.name;
  } else {
    EXPECT_NO_THROW(load_experiment(f));  // the file alone is well formed
  }
  EXPECT_INPUT_ERROR(load_experiment_inputs(f), f, c.expected_line, c.message) << c.name;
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

TEST(LoadExperiment, Scenario3ViaStarts) {
  const Experiment e = load_experiment(kSource + "/config/scenario3.yaml");
  EXPECT_EQ(e.name, "scenario3");
  EXPECT_TRUE(fs::equivalent(e.world, kSource + "/worlds/scenario3.sdf"));
  EXPECT_EQ(e.seed, 3u);
  EXPECT_EQ(e.repetitions, 3);
  EXPECT_EQ(e.behaviors, (std::vector<std::string>{"avoid", "wander", "attract"}));
  EXPECT_EQ(method_names(e.methods), (std::vector<std::string>{"knee", "lsq"}));
  EXPECT_STREQ(method_name(e.default_method), "knee");  // the one default (kDefaultMethod)
  ASSERT_EQ(e.demonstrations.size(), 2u);
  EXPECT_EQ(e.demonstrations[0].name, "direct");
  EXPECT_EQ(e.demonstrations[1].name, "detour");
  // the detour's route: the fork, the north leg's centre line x = -1, the east leg's y = 3, the goal's x = 5
  const auto& w = e.demonstrations[1].route.waypoints_W;
  ASSERT_EQ(w.size(), 4u);
  EXPECT_EQ(w[1], Vec2(-1.0, 3.0));
  EXPECT_EQ(w[2], Vec2(5.0, 3.0));
  ASSERT_EQ(e.validation.size(), 3u);
  const char* names[] = {"fork", "approach", "east_leg"};
  for (int i = 0; i < 3; ++i) {
    const ValidationStart& v = e.validation[i];
    SCOPED_TRACE(names[i]);
    EXPECT_EQ(v.name, names[i]);
    EXPECT_EQ(v.judge, Judge::kVia);
    ASSERT_EQ(v.via.size(), 2u);
    EXPECT_EQ(v.via[0].name, "narrow");
    EXPECT_EQ(v.via[0].box, (Region{0.5, 2.5, -0.5, 0.5}));
    EXPECT_EQ(v.via[1].name, "detour");
    EXPECT_EQ(v.via[1].box, (Region{-2.0, 2.0, 2.0, 4.0}));
    EXPECT_EQ(v.goal.xy_W.x, 5.0);
    EXPECT_EQ(v.goal.xy_W.y, 0.0);
    EXPECT_EQ(v.goal.radius_m, 1.0);
    EXPECT_EQ(outcome_names(v.outcomes()), (std::vector<std::string>{"via_narrow", "via_detour", "reached_goal", "stopped"}));
    EXPECT_EQ(outcome_name(v.expected("detour")), "via_detour");
  }
  EXPECT_EQ(outcome_name(e.validation[0].expected("direct")), "via_narrow");
  EXPECT_EQ(outcome_name(e.validation[1].expected("direct")), "via_narrow");
  EXPECT_EQ(outcome_name(e.validation[2].expected("direct")), "via_detour");
  EXPECT_EQ(e.validation[0].start.x, -1.0);
  EXPECT_EQ(e.validation[1].start.x, -4.0);
  // the east leg's start is inside the detour region (the start pose counts as entered)
  EXPECT_TRUE(e.validation[2].via[1].box.contains(e.validation[2].start.position()));
  EXPECT_FALSE(e.validation[0].via[0].box.contains(e.validation[0].start.position()));
  EXPECT_FALSE(e.validation[0].via[1].box.contains(e.validation[0].start.position()));
  // the loader's checks against the world: starts and routes inside, no route through a block
  const LoadedExperiment x = load_experiment_inputs(kSource + "/config/scenario3.yaml");
  EXPECT_EQ(x.world.models.size(), 9u);
}

TEST(ValidationStart, OutcomeNamesOfTheOtherJudges) {
  ValidationStart c;
  EXPECT_EQ(outcome_names(c.outcomes()), (std::vector<std::string>{"traversed", "refused"}));
  c.judge = Judge::kGoal;
  EXPECT_EQ(outcome_names(c.outcomes()), (std::vector<std::string>{"reached_goal", "stopped"}));
  c.judge = Judge::kVia;
  EXPECT_EQ(outcome_names(c.outcomes()), (std::vector<std::string>{"reached_goal", "stopped"}));  // no regions
  ViaRegion r{"a", {0, 1, 0, 1}};
  EXPECT_TRUE(r.box.contains({0, 1}));  // closed: the edges count
  EXPECT_TRUE(r.box.contains({0.5, 0.5}));
  EXPECT_FALSE(r.box.contains({1.0000001, 0.5}));
  EXPECT_FALSE(r.box.contains({0.5, -1e-9}));
}

// A valid experiment with one via start, one line per entry.
std::vector<std::string> via_lines() {
  return {
      "name: t",                                                                              // 1
      "world: " + kSource + "/worlds/scenario3.sdf",                                          // 2
      "behaviors: [avoid, wander, attract]",                                                  // 3
      "methods: [lsq]",                                                                       // 4
      "demonstrations:",                                                                      // 5
      "  - name: direct",                                                                     // 6
      "    start: [-5.0, 0.0, 0]",                                                            // 7
      "    route: {waypoints: [[-1.0, 0.0], [4.4, 0.0]]}",                                    // 8
      "  - name: detour",                                                                     // 9
      "    start: [-5.0, 0.0, 0]",                                                            // 10
      "    route: {waypoints: [[-1.0, 0.0], [-1.0, 3.0], [5.0, 3.0], [5.0, 0.6]]}",           // 11
      "validation:",                                                                          // 12
      "  starts:",                                                                            // 13
      "    - name: fork",                                                                     // 14
      "      start: [-1.0, 0.0, 0]",                                                          // 15
      "      judge: via",                                                                     // 16
      "      via:",                                                                           // 17
      "        narrow: [0.5, 2.5, -0.5, 0.5]",                                                // 18
      "        detour: [-2.0, 2.0, 2.0, 4.0]",                                                // 19
      "      goal: [5.0, 0.0, 1.0]",                                                          // 20
      "      expect: {direct: via_narrow, detour: via_detour}",                               // 21
  };
}

TEST(LoadExperiment, TheBaseOfTheViaCasesIsValid) {
  TempDir tmp;
  const Experiment e = load_experiment(write_experiment(tmp.path, "via", via_lines()));
  ASSERT_EQ(e.validation.size(), 1u);
  EXPECT_EQ(e.validation[0].via.size(), 2u);
  EXPECT_EQ(outcome_name(e.validation[0].expected("direct")), "via_narrow");
  // reached_goal and stopped are outcomes of a via start too; regions that only touch are allowed
  std::vector<std::string> l = via_lines();
  l[18] = "        detour: [2.5, 3.0, -0.5, 0.5]";  // shares the edge x = 2.5 with narrow
  l[20] = "      expect: {direct: reached_goal, detour: stopped}";
  const Experiment e2 = load_experiment(write_experiment(tmp.path, "via2", l));
  EXPECT_EQ(outcome_name(e2.validation[0].expected("detour")), "stopped");
}

struct ViaBadCase {
  const char* name;
  std::vector<std::pair<int, std::string>> edits;  ///< (1-based line of via_lines(), replacement; "" removes it)
  int expected_line;
  const char* message;
};

void PrintTo(const ViaBadCase& c, std::ostream* os) { *os << c.name; }

class BadViaStart : public ::testing::TestWithParam<ViaBadCase> {};

TEST_P(BadViaStart, ThrowsInputErrorWithFileAndLine) {
  const ViaBadCase c = GetParam();
  std::vector<std::string> lines = via_lines();
  std::vector<std::pair<int, std::string>> edits = c.edits;
  std::sort(edits.begin(), edits.end(), [](const auto& a, const auto& b) { return a.first > b.first; });  // bottom up
  for (const auto& [line, text] : edits) {
    if (text.empty())
      lines.erase(lines.begin() + (line - 1));
    else
      lines[line - 1] = text;
  }
  TempDir tmp;
  const std::string f = write_experiment(tmp.path, c.name, lines);
  EXPECT_INPUT_ERROR(load_experiment(f), f, c.expected_line, c.message) << c.name;
}

INSTANTIATE_TEST_SUITE_P(
    Table, BadViaStart,
    ::testing::Values(
        ViaBadCase{"unknown_judge", {{16, "      judge: vai"}}, 16, "expected corridor, goal or via, got 'vai'"},
        ViaBadCase{"no_goal", {{20, ""}}, 14, "goal: is required for a via start"},
        ViaBadCase{"goal_radius_zero", {{20, "      goal: [5.0, 0.0, 0]"}}, 20, "radius"},
        ViaBadCase{"no_regions", {{17, ""}, {18, ""}, {19, ""}}, 14, "via: is required for a via start"},
        ViaBadCase{"regions_not_a_map", {{17, "      via: [0.5, 2.5, -0.5, 0.5]"}, {18, ""}, {19, ""}}, 17, "non-empty map"},
        ViaBadCase{"regions_empty_map", {{17, "      via: {}"}, {18, ""}, {19, ""}}, 17, "non-empty map"},
        ViaBadCase{"region_x_reversed", {{18, "        narrow: [2.5, 0.5, -0.5, 0.5]"}}, 18, "via.narrow: empty region"},
        ViaBadCase{"region_no_height", {{18, "        narrow: [0.5, 2.5, 0.5, 0.5]"}}, 18, "empty region"},
        ViaBadCase{"region_three_numbers", {{18, "        narrow: [0.5, 2.5, -0.5]"}}, 18, "4 numbers"},
        ViaBadCase{"region_word", {{18, "        narrow: [0.5, 2.5, -0.5, high]"}}, 18, "expected [x_min, x_max, y_min, y_max]"},
        ViaBadCase{"region_infinite", {{18, "        narrow: [0.5, .inf, -0.5, 0.5]"}}, 18, "finite"},
        ViaBadCase{"region_bad_name", {{18, "        Narrow-1: [0.5, 2.5, -0.5, 0.5]"}}, 18, "may hold only a-z, 0-9 and '_'"},
        ViaBadCase{"regions_overlap", {{19, "        detour: [2.0, 3.0, 0.0, 4.0]"}}, 19, "overlaps region 'narrow'"},
        ViaBadCase{"region_twice", {{19, "        narrow: [-2.0, 2.0, 2.0, 4.0]"}}, 19, "defined twice"},
        ViaBadCase{"expect_unknown_region", {{21, "      expect: {direct: via_narow, detour: via_detour}"}}, 21,
                   "no region named 'narow'"},
        ViaBadCase{"expect_corridor_outcome", {{21, "      expect: {direct: traversed}"}}, 21,
                   "'traversed' is not an outcome of this via start (via_narrow, via_detour, reached_goal, stopped)"},
        ViaBadCase{"expect_unknown_demo", {{21, "      expect: {bold: via_narrow}"}}, 21, "no demonstration named 'bold'"},
        ViaBadCase{"via_on_a_goal_start", {{16, "      judge: goal"}, {21, "      expect: {direct: reached_goal}"}}, 17, "unknown key 'validation.starts[0].via'"},
        ViaBadCase{"exit_on_a_via_start", {{20, "      goal: [5.0, 0.0, 1.0]\n      exit: [5.3, 9.0, -4.1, 4.1]"}}, 21, "exit"}),
    [](const ::testing::TestParamInfo<ViaBadCase>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace fuselab
