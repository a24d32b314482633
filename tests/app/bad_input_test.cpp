// End-to-end bad input through the built `fuselab` binary: every case must exit 2 with exactly one
// line on stderr, `fuselab: ` then a message naming the problem (FILE:LINE where the format has
// lines), and must leave nothing behind in the folder it ran in (no output file, no output folder).
// The module tests check each parser's messages in detail; this table checks the whole path from
// the command line to the exit code, for every kind of input a user hands FuseLab.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "fuselab_process.h"

namespace fs = std::filesystem;
using namespace fuselab::test;

namespace {

const std::string kBad = FUSELAB_TEST_DATA_DIR "/bad/";
const std::string kSrc = FUSELAB_SOURCE_DIR "/";

/// One bad input. In args and expect, "@bad/" stands for tests/data/bad/ and "@src/" for the source tree.
struct BadCase {
  const char* name;
  std::vector<std::string> args;
  std::string expect;          ///< a substring of the one stderr line that names the problem
  bool existing_out = false;   ///< the run is given --out out/ which already holds out/keep.txt
};

// How gtest names a case in its output (instead of the struct's bytes).
void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

std::string expand(std::string s) {
  for (const auto& [key, value] : {std::pair<std::string, std::string>{"@bad/", kBad}, {"@src/", kSrc}}) {
    for (std::size_t at; (at = s.find(key)) != std::string::npos;) s.replace(at, key.size(), value);
  }
  return s;
}

// A drive that would run (short, fixed command) if its inputs were good.
std::vector<std::string> drive(std::string world, std::vector<std::string> more = {}) {
  std::vector<std::string> a = {"drive", std::move(world), "--start", "0,0,0", "--cmd", "0.2,0", "--duration", "0.5"};
  a.insert(a.end(), more.begin(), more.end());
  return a;
}
std::vector<std::string> drive_ok(std::vector<std::string> more) { return drive("@bad/good_small.sdf", std::move(more)); }
std::vector<std::string> learn(std::string rec, std::vector<std::string> more = {}) {
  std::vector<std::string> a = {"learn", std::move(rec), "--behaviors", "avoid,wander"};
  a.insert(a.end(), more.begin(), more.end());
  return a;
}
// fuselab map on scenario 3 (or another experiment) into m.csv, with --start fork unless given.
std::vector<std::string> map(std::vector<std::string> more, std::string experiment = "@src/config/scenario3.yaml") {
  std::vector<std::string> a = {"map", std::move(experiment), "--out", "m.csv"};
  if (std::find(more.begin(), more.end(), "--start") == more.end()) a.insert(a.end(), {"--start", "fork"});
  a.insert(a.end(), more.begin(), more.end());
  return a;
}
// drive with a CLI argument replaced: the base command minus `flag`'s value, then flag=value.
std::vector<std::string> drive_arg(const std::string& flag, const std::string& value) {
  std::vector<std::string> a = {"drive", "@bad/good_small.sdf"};
  const std::vector<std::pair<std::string, std::string>> base = {{"--start", "0,0,0"}, {"--cmd", "0.2,0"}, {"--duration", "0.5"}};
  for (const auto& [f, v] : base) {
    if (f == flag) continue;
    if ((flag == "--weights" || flag == "--joystick") && f == "--cmd") continue;
    a.push_back(f);
    a.push_back(v);
  }
  a.push_back(flag);
  a.push_back(value);
  return a;
}

const std::vector<BadCase>& cases() {
  static const std::vector<BadCase> c = {
      // --- SDF worlds ------------------------------------------------------------------------------
      {"sdf_missing_file", drive("@bad/no_such_world.sdf"), "@bad/no_such_world.sdf: cannot read file"},
      {"sdf_is_a_directory", drive("@bad/"), "@bad/: cannot read file"},
      {"sdf_empty", drive("@bad/empty.sdf"), "@bad/empty.sdf"},
      {"sdf_malformed_xml", drive("@bad/malformed_xml.sdf"), "@bad/malformed_xml.sdf:"},
      {"sdf_not_sdf", drive("@bad/not_sdf.sdf"), "@bad/not_sdf.sdf"},
      {"sdf_box_negative", drive("@bad/box_negative.sdf"), "@bad/box_negative.sdf:9:"},
      {"sdf_box_zero", drive("@bad/box_zero.sdf"), "@bad/box_zero.sdf:9:"},
      {"sdf_box_nan", drive("@bad/box_nan.sdf"), "@bad/box_nan.sdf:9:"},
      {"sdf_cylinder_negative_radius", drive("@bad/cylinder_negative_radius.sdf"), "@bad/cylinder_negative_radius.sdf:9:"},
      {"sdf_sphere_zero_radius", drive("@bad/sphere_zero_radius.sdf"), "@bad/sphere_zero_radius.sdf:9:"},
      {"sdf_mesh_missing", drive("@bad/mesh_missing.sdf"), "no_such_mesh.stl"},
      {"sdf_fiducial_id_64", drive("@bad/fiducial_id_64.sdf"), "@bad/fiducial_id_64.sdf:6:"},
      {"sdf_fiducial_id_word", drive("@bad/fiducial_id_word.sdf"), "@bad/fiducial_id_word.sdf:6:"},
      {"sdf_fiducial_id_negative", drive("@bad/fiducial_id_negative.sdf"), "@bad/fiducial_id_negative.sdf:6:"},
      {"sdf_unknown_element", drive("@bad/unknown_element.sdf"), "sttatic"},
      {"sdf_collision_without_geometry", drive("@bad/collision_without_geometry.sdf"), "@bad/collision_without_geometry.sdf:7:"},
      {"sdf_dynamic_negative_mass", drive("@bad/dynamic_negative_mass.sdf"), "@bad/dynamic_negative_mass.sdf:"},
      {"sdf_laser_retro_word", drive("@bad/laser_retro_word.sdf"), "@bad/laser_retro_word.sdf:"},
      // --- URDF robots -----------------------------------------------------------------------------
      {"urdf_missing_file", drive_ok({"--robot", "@bad/no_such_robot.urdf"}), "@bad/no_such_robot.urdf: cannot read file"},
      {"urdf_malformed", drive_ok({"--robot", "@bad/urdf_malformed.urdf"}), "@bad/urdf_malformed.urdf:"},
      {"urdf_no_links", drive_ok({"--robot", "@bad/urdf_no_links.urdf"}), "@bad/urdf_no_links.urdf:2: URDF has no <link>"},
      {"urdf_negative_mass", drive_ok({"--robot", "@bad/urdf_negative_mass.urdf"}), "@bad/urdf_negative_mass.urdf:4:"},
      {"urdf_mass_word", drive_ok({"--robot", "@bad/urdf_mass_word.urdf"}), "@bad/urdf_mass_word.urdf:4:"},
      {"urdf_inertia_not_pd", drive_ok({"--robot", "@bad/urdf_inertia_not_pd.urdf"}), "@bad/urdf_inertia_not_pd.urdf:4:"},
      {"urdf_box_zero", drive_ok({"--robot", "@bad/urdf_box_zero.urdf"}), "@bad/urdf_box_zero.urdf:5:"},
      {"urdf_mesh_missing", drive_ok({"--robot", "@bad/urdf_mesh_missing.urdf"}), "no_such_chassis.stl"},
      {"urdf_joint_missing_link", drive_ok({"--robot", "@bad/urdf_joint_missing_link.urdf"}), "@bad/urdf_joint_missing_link.urdf:8:"},
      {"urdf_revolute_no_limit", drive_ok({"--robot", "@bad/urdf_revolute_no_limit.urdf"}), "@bad/urdf_revolute_no_limit.urdf:8:"},
      // a loop of links beside the root's tree: it hung the robot builder before the tree check
      {"urdf_loop_apart_from_root", drive_ok({"--robot", "@bad/urdf_loop_apart_from_root.urdf"}), "@bad/urdf_loop_apart_from_root.urdf:7: link 'left' is not reached"},
      // --- robot config YAML -----------------------------------------------------------------------
      {"config_missing_file", drive_ok({"--robot-config", "@bad/no_such_config.yaml"}), "@bad/no_such_config.yaml"},
      {"config_unknown_section", drive_ok({"--robot-config", "@bad/config_unknown_section.yaml"}), "@bad/config_unknown_section.yaml:4:"},
      {"config_unknown_key", drive_ok({"--robot-config", "@bad/config_unknown_key.yaml"}), "@bad/config_unknown_key.yaml:4:"},
      {"config_wrong_type", drive_ok({"--robot-config", "@bad/config_wrong_type.yaml"}), "@bad/config_wrong_type.yaml:3:"},
      {"config_out_of_range", drive_ok({"--robot-config", "@bad/config_out_of_range.yaml"}), "@bad/config_out_of_range.yaml:3:"},
      {"config_nan", drive_ok({"--robot-config", "@bad/config_nan.yaml"}), "@bad/config_nan.yaml:3:"},
      {"config_inf", drive_ok({"--robot-config", "@bad/config_inf.yaml"}), "@bad/config_inf.yaml:4:"},
      {"config_period_not_multiple", drive_ok({"--robot-config", "@bad/config_period_not_multiple.yaml"}), "@bad/config_period_not_multiple.yaml:4:"},
      {"config_bad_solver", drive_ok({"--robot-config", "@bad/config_bad_solver.yaml"}), "@bad/config_bad_solver.yaml:3:"},
      {"config_malformed", drive_ok({"--robot-config", "@bad/config_malformed.yaml"}), "@bad/config_malformed.yaml:"},
      {"config_urdf_missing", drive_ok({"--robot-config", "@bad/config_urdf_missing.yaml"}), "no_such_robot.urdf"},
      {"config_section_scalar", drive_ok({"--robot-config", "@bad/config_section_scalar.yaml"}), "@bad/config_section_scalar.yaml:2:"},
      {"config_zero_samples", drive_ok({"--robot-config", "@bad/config_zero_samples.yaml"}), "@bad/config_zero_samples.yaml:4:"},
      {"config_kinematic_nested", drive_ok({"--robot-config", "@bad/config_kinematic_nested.yaml"}), "@bad/config_kinematic_nested.yaml:3:"},
      // --- recordings (fuselab learn) and joystick timelines ---------------------------------------
      {"rec_missing_file", learn("@bad/no_such_recording.csv"), "@bad/no_such_recording.csv: cannot read file"},
      {"rec_empty", learn("@bad/rec_empty.csv"), "@bad/rec_empty.csv"},
      {"rec_header_only", learn("@bad/rec_header_only.csv"), "@bad/rec_header_only.csv:"},
      {"rec_ragged", learn("@bad/rec_ragged.csv"), "@bad/rec_ragged.csv:3:"},
      {"rec_not_number", learn("@bad/rec_not_number.csv"), "@bad/rec_not_number.csv:3:"},
      {"rec_nan", learn("@bad/rec_nan.csv"), "@bad/rec_nan.csv:3:"},
      {"rec_inf", learn("@bad/rec_inf.csv"), "@bad/rec_inf.csv:3:"},
      {"rec_missing_column", learn("@bad/rec_missing_column.csv"), "cmd_omega_radps"},
      {"rec_behavior_absent", learn("@bad/rec_no_wander.csv"), "wander"},
      {"rec_behavior_twice", {"learn", "@bad/rec_good.csv", "--behaviors", "avoid,avoid"}, "avoid"},
      {"joystick_axis_out_of_range", drive_arg("--joystick", "@bad/joystick_axis_out_of_range.csv"), "@bad/joystick_axis_out_of_range.csv:3:"},
      {"joystick_nan", drive_arg("--joystick", "@bad/joystick_nan.csv"), "@bad/joystick_nan.csv:3:"},
      // --- command-line arguments ------------------------------------------------------------------
      {"cli_start_count", drive_arg("--start", "1,2"), "--start:"},
      {"cli_start_word", drive_arg("--start", "a,b,c"), "--start:"},
      {"cli_start_nan", drive_arg("--start", "nan,0,0"), "--start:"},
      {"cli_start_inf", drive_arg("--start", "0,inf,0"), "--start:"},
      {"cli_start_trailing_comma", drive_arg("--start", "0,0,0,"), "--start:"},
      {"cli_start_outside_world", drive_arg("--start", "1000,0,0"), "--start: the start is outside"},
      {"cli_cmd_count", drive_arg("--cmd", "0.2,0,1"), "--cmd:"},
      {"cli_cmd_nan", drive_arg("--cmd", "nan,0"), "--cmd:"},
      {"cli_duration_negative", drive_arg("--duration", "-1"), "--duration"},
      {"cli_duration_nan", drive_arg("--duration", "nan"), "--duration"},
      {"cli_duration_inf", drive_arg("--duration", "inf"), "--duration"},
      {"cli_duration_word", drive_arg("--duration", "long"), "--duration"},
      {"cli_goal_radius_negative", drive_ok({"--goal", "3,0,-1"}), "--goal:"},
      {"cli_goal_outside_world", drive_ok({"--goal", "0,500,1"}), "--goal:"},
      {"cli_weights_negative", drive_arg("--weights", "avoid=-1"), "--weights:"},
      {"cli_weights_unknown", drive_arg("--weights", "avoid=1,flee=2"), "flee"},
      {"cli_weights_nan", drive_arg("--weights", "avoid=nan"), "--weights:"},
      {"cli_weights_twice", drive_arg("--weights", "avoid=1,avoid=2"), "--weights:"},
      {"cli_bench_start_outside_world", {"bench", "--start", "500,0,0", "--reps", "1", "--duration", "1"}, "--start: the start is outside"},
      {"cli_bench_camera_start_outside_world", {"bench", "--camera-start", "0,500,0", "--reps", "1", "--duration", "1"},
       "--camera-start: the start is outside"},
      {"cli_no_command_source", {"drive", "@bad/good_small.sdf", "--start", "0,0,0"}, "--weights"},
      {"cli_two_command_sources", drive_ok({"--weights", "avoid=1"}), "--weights"},
      {"cli_seed_negative", drive_ok({"--seed", "-3"}), "--seed"},
      {"cli_seed_word", drive_ok({"--seed", "abc"}), "--seed"},
      {"cli_out_not_empty", drive_ok({"--out", "out"}), "--out: out is not empty", true},
      {"cli_unknown_option", drive_ok({"--sped", "3"}), "drive: unrecognised argument '--sped'"},
      {"cli_unknown_option_before_the_world", {"drive", "--sped", "3"}, "drive: unrecognised argument '--sped'"},
      {"cli_unknown_command", {"fly", "@bad/good_small.sdf"}, "unknown command 'fly'; the commands are drive world learn"},
      {"cli_learn_method", learn("@bad/rec_good.csv", {"--method", "magic"}), "--method"},
      {"cli_learn_one_behavior", {"learn", "@bad/rec_good.csv", "--behaviors", "avoid"}, "--behaviors"},
      {"cli_learn_outlier_bound_nan", learn("@bad/rec_good.csv", {"--outlier-bound", "nan"}), "--outlier-bound"},
      {"cli_learn_outlier_bound_negative", learn("@bad/rec_good.csv", {"--outlier-bound", "-2"}), "--outlier-bound"},
      {"cli_learn_bootstrap_negative", learn("@bad/rec_good.csv", {"--bootstrap", "-5"}), "--bootstrap"},
      {"cli_learn_knee_fraction_zero", learn("@bad/rec_good.csv", {"--method", "knee", "--knee-fraction", "0"}), "--knee-fraction: must be in (0, 1)"},
      {"cli_learn_knee_fraction_one", learn("@bad/rec_good.csv", {"--method", "knee", "--knee-fraction", "1"}), "--knee-fraction: must be in (0, 1)"},
      {"cli_learn_knee_margin_below_one", learn("@bad/rec_good.csv", {"--method", "knee", "--knee-margin", "0.9"}), "--knee-margin: must be ≥ 1"},
      // every wander vector parallel to avoid's: the fused direction never depends on the weight
      {"learn_knee_flat_objective", learn("@bad/rec_knee_flat.csv", {"--method", "knee"}), "@bad/rec_knee_flat.csv: no estimate (knee): J is flat"},
      // both records turn the other way than the fusion can (non_positive): the paper's learner keeps none
      {"learn_paper_no_usable_record", learn("@bad/rec_knee_flat.csv", {"--method", "paper"}),
       "@bad/rec_knee_flat.csv: no estimate (paper): no usable record among 2 (dropped: 2 non_positive)"},
      {"exp_generalization_too_narrow", {"run", "@bad/exp_generalization_too_narrow.yaml", "--out", "out"},
       "@bad/exp_generalization_too_narrow.yaml:51: generalization.widths_m: the robot (0.381 m across) does not fit a 0.45 m corridor"},
      {"exp_generalization_demo_missing", {"run", "@bad/exp_generalization_demo_missing.yaml", "--out", "out"},
       "@bad/exp_generalization_demo_missing.yaml:51: generalization.demonstrated_width_m: demonstration 'medium' has no width"},
      {"exp_scenario3_no_goal", {"run", "@bad/exp_scenario3_no_goal.yaml", "--out", "out"},
       "@bad/exp_scenario3_no_goal.yaml:7: behaviors: attract needs a goal, and the world"},
      {"cli_calibrate_seeds_zero", {"calibrate", "--seeds", "0"}, "--seeds"},
      {"cli_calibrate_width_word", {"calibrate", "--corridors", "0.9,wide"}, "--corridors"},
      {"cli_calibrate_headroom_below_one", {"calibrate", "--headroom", "0.5"}, "--headroom"},
      {"cli_world_widths_word", {"world", "corridors", "--widths", "1,wide", "--out", "w.sdf"}, "--widths"},
      {"cli_world_widths_negative", {"world", "corridors", "--widths", "1,-0.5", "--out", "w.sdf"}, "width"},
      {"cli_world_arena_size_negative", {"world", "arena", "--size", "-10", "--out", "w.sdf"}, "size"},
      {"cli_world_arena_obstacles_negative", {"world", "arena", "--obstacles", "-4", "--out", "w.sdf"}, "obstacles"},
      {"cli_seed_fraction", drive_ok({"--seed", "1.5"}), "--seed"},
      {"cli_world_goal_id_64", {"world", "corridors", "--goal-id", "64", "--out", "w.sdf"}, "64"},
      {"cli_world_fork_approach_not_wider", {"world", "fork", "--approach-width", "0.9", "--out", "w.sdf"}, "--approach-width: must be wider"},
      {"cli_world_fork_detour_too_narrow", {"world", "fork", "--detour-width", "1", "--out", "w.sdf"}, "--detour-width"},
      {"experiment_via_overlap", {"run", "@bad/experiment_via_overlap.yaml", "--out", "out"},
       "@bad/experiment_via_overlap.yaml:17: validation.starts[0].via.detour: overlaps region 'narrow'"},
      {"cli_map_via_overlap", map({"--weights-grid", "wander=1:2:2"}, "@bad/experiment_via_overlap.yaml"),
       "@bad/experiment_via_overlap.yaml:17:"},
      {"cli_map_unknown_start", map({"--start", "nowhere", "--weights-grid", "wander=1:2:2"}),
       "--start: no validation start 'nowhere'"},
      {"cli_map_grid_unknown_behavior", map({"--weights-grid", "wonder=1:2:2"}), "--weights-grid: 'wonder' is not a behavior"},
      {"cli_map_log_grid_from_zero", map({"--weights-grid", "wander=0:2:3", "--log"}), "--weights-grid:"},
      {"cli_map_weight_also_on_grid", map({"--weights-grid", "wander=1:2:2,attract=1:2:2", "--weights", "wander=3"}),
       "--weights: 'wander' is on the grid"},
      {"cli_map_weight_missing", map({"--weights-grid", "wander=1:2:2"}), "--weights: give the weight of 'attract'"},
      {"cli_world_fork_block_word", {"world", "fork", "--block-width", "wide", "--out", "w.sdf"}, "--block-width"},
      {"cli_paper_snapshot_width_zero", {"paper", "--snapshot-width", "0", "--out", "out"},
       "--snapshot-width: must be between 100 and 4096 pixels, got 0"},
      {"cli_run_snapshot_width_huge", {"run", "@src/config/scenario2.yaml", "--snapshot-width", "100000", "--out", "out"},
       "--snapshot-width: must be between 100 and 4096 pixels, got 100000"},
      {"cli_run_snapshot_width_word", {"run", "@src/config/scenario2.yaml", "--snapshot-width", "wide", "--out", "out"},
       "--snapshot-width"},
      {"cli_drive_snapshot_width_zero", drive_ok({"--snapshot-every", "1", "--snapshot-width", "0"}),
       "--snapshot-width: must be between 100 and 4096 pixels, got 0"},
      {"cli_drive_video_odd_width", drive_ok({"--video", "v.mp4", "--snapshot-width", "701"}),
       "--snapshot-width: a video needs an even width"},
      {"cli_drive_snapshot_width_fraction", drive_ok({"--snapshot-every", "1", "--snapshot-width", "1000.5"}), "--snapshot-width"},
      {"cli_demo_snapshot_width_huge", {"demo", "@src/config/scenario2.yaml", "--demo", "traverse", "--snapshot-width", "100000", "--out", "out"},
       "--snapshot-width: must be between 100 and 4096 pixels, got 100000"},
  };
  return c;
}

class BadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadInput, ExitsTwoWithOneLineNamingTheProblemAndWritesNothing) {
  const BadCase& c = GetParam();
  TempDir tmp;
  const fs::path cwd = tmp.path() / "cwd", capture = tmp.path() / "capture";
  fs::create_directories(cwd);
  fs::create_directories(capture);
  if (c.existing_out) {
    fs::create_directories(cwd / "out");
    std::ofstream(cwd / "out" / "keep.txt") << "an earlier run's file\n";
  }
  const std::vector<std::string> before = listing(cwd);

  std::vector<std::string> args;
  for (const auto& a : c.args) args.push_back(expand(a));
  const Result r = run_fuselab(args, cwd, capture);

  EXPECT_EQ(r.exit_code, 2) << "stderr: " << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.rfind("fuselab: ", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "not exactly one line: " << r.err;
  EXPECT_EQ(r.err.back(), '\n');
  const std::string expect = expand(c.expect);
  EXPECT_NE(r.err.find(expect), std::string::npos) << "expected '" << expect << "' in: " << r.err;
  EXPECT_EQ(r.err.find("terminate called"), std::string::npos);
  EXPECT_EQ(listing(cwd), before) << "the failed run left files behind";
  if (c.existing_out) {
    EXPECT_EQ(slurp(cwd / "out" / "keep.txt"), "an earlier run's file\n");
  }
}

INSTANTIATE_TEST_SUITE_P(Table, BadInput, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<BadCase>& i) { return std::string(i.param.name); });

TEST(BadInputTable, HasAtLeastFortyCasesWithUniqueNames) {
  std::vector<std::string> names;
  for (const auto& c : cases()) names.emplace_back(c.name);
  EXPECT_GE(names.size(), 40u);
  std::sort(names.begin(), names.end());
  EXPECT_EQ(std::adjacent_find(names.begin(), names.end()), names.end());
}


// --- the guards of Simulation::bookkeeping: leaving the world ends a run (exit 0), tipping fails it ---

/// Reads the number after `key` ("x 1.25" → 1.25) in a guard's message; NaN when absent.
double number_after(const std::string& text, const std::string& key) {
  const std::size_t at = text.find(key);
  if (at == std::string::npos) return std::nan("");
  return std::strtod(text.c_str() + at + key.size(), nullptr);
}

struct GuardRun {
  Result r;
  std::vector<std::string> out_files;  ///< what the run left in its --out folder
  nlohmann::json outcome;              ///< its outcome.json (null when none)
  std::vector<std::vector<double>> trajectory;  ///< its trajectory.csv rows (t, x, y, yaw, v, omega)
};

GuardRun run_guarded(std::vector<std::string> args) {
  TempDir tmp;
  const fs::path cwd = tmp.path() / "cwd", capture = tmp.path() / "capture";
  fs::create_directories(cwd);
  fs::create_directories(capture);
  for (auto& a : args) a = expand(a);
  args.insert(args.end(), {"--out", "out"});
  GuardRun g;
  g.r = run_fuselab(args, cwd, capture);
  if (fs::exists(cwd / "out")) g.out_files = listing(cwd / "out");
  if (fs::exists(cwd / "out/outcome.json")) g.outcome = nlohmann::json::parse(slurp(cwd / "out/outcome.json"));
  std::istringstream csv(slurp(cwd / "out/trajectory.csv"));
  std::string line;
  std::getline(csv, line);  // the header
  while (std::getline(csv, line)) {
    std::vector<double> row;
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) row.push_back(std::stod(cell));
    g.trajectory.push_back(row);
  }
  return g;
}

void expect_one_failure_line(const Result& r, const std::string& what) {
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(r.err.rfind("fuselab: run failed: " + what, 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

const std::vector<std::string> kDriveOutputs = {"outcome.json", "trajectory.csv", "trajectory.json"};

// good_small.sdf's only model is a 1 x 1 m box at (3, 0), so the world's bounds (its models' box grown
// by 5 m) end at y = 0.5 + 5 = 5.5 m. Driving north at 1 m/s from the origin with the drive's 0.3 m/s²
// ramp takes at least 3.33 s + (5.5 - 1.67 m) / 1 m/s = 7.17 s; the guard runs once per 0.1 s tick,
// in which the robot moves at most 0.1 m. The run ends there, an outcome like any other: exit 0.
TEST(NumericGuards, RobotLeavingTheWorldEndsTheRunWhereItLeft) {
  const GuardRun g = run_guarded({"drive", "@bad/good_small.sdf", "--start", "0,0,90", "--cmd", "1,0", "--duration", "30"});
  EXPECT_EQ(g.r.exit_code, 0) << g.r.err;
  EXPECT_EQ(g.r.err, "");
  EXPECT_EQ(g.out_files, kDriveOutputs);
  ASSERT_TRUE(g.outcome.is_object());
  EXPECT_EQ(g.outcome["end"], "left_world");
  const double t = g.outcome["duration_s"].get<double>(), y = g.outcome["final"]["y_m"].get<double>();
  EXPECT_GE(y, 5.5);
  EXPECT_LE(y, 5.5 + 0.1 + 1e-9);
  EXPECT_GE(t, 7.17 - 0.1);
  EXPECT_LE(t, 8.0);
  ASSERT_FALSE(g.trajectory.empty());
  EXPECT_EQ(g.trajectory.back()[0], t);
  EXPECT_EQ(g.trajectory.back()[2], y);
}

// tests/data/worlds/open_wall.sdf: one 6 m wall through the origin at 45°, so the bounds are
// |x|, |y| <= (3 + 0.1) cos 45° + 5 = 7.1920310216782974 m. From (1, -1) facing south-east, away from
// the wall, avoid + wander sees nothing within 2 m and free space ahead: the controller drives straight
// at v_fwd = 0.3 m/s (1 s of the 0.3 m/s² ramp costs 0.5 s) and crosses x = 7.192 after
// (7.192 - 1) * sqrt(2) / 0.3 + 0.5 = 29.69 s, long before the 60 s.
TEST(NumericGuards, AWanderingRobotThatLeavesAnOpenWorldEndsThereWithItsOutputs) {
  const double bound = 3.1 * std::cos(M_PI / 4) + 5.0;
  const GuardRun g = run_guarded({"drive", FUSELAB_TEST_DATA_DIR "/worlds/open_wall.sdf", "--start", "1,-1,-45", "--weights",
                                  "avoid=1,wander=1", "--duration", "60"});
  EXPECT_EQ(g.r.exit_code, 0) << g.r.err;
  EXPECT_EQ(g.out_files, kDriveOutputs);
  ASSERT_TRUE(g.outcome.is_object());
  EXPECT_EQ(g.outcome["end"], "left_world");
  EXPECT_FALSE(g.outcome["stalled"].get<bool>());
  const double t = g.outcome["duration_s"].get<double>();
  EXPECT_NEAR(t, (bound - 1.0) * std::sqrt(2.0) / 0.3 + 0.5, 0.3);
  ASSERT_GE(g.trajectory.size(), 2u);
  auto outside = [&](const std::vector<double>& row) { return std::abs(row[1]) > bound || std::abs(row[2]) > bound; };
  // the last row is where the guard found the robot: outside, by at most one tick at 0.3 m/s
  const std::vector<double>& last = g.trajectory.back();
  EXPECT_TRUE(outside(last)) << last[1] << ", " << last[2];
  EXPECT_LE(std::max(std::abs(last[1]), std::abs(last[2])), bound + 0.03 + 1e-6);
  EXPECT_EQ(last[0], t);
  EXPECT_EQ(last[1], g.outcome["final"]["x_m"].get<double>());
  EXPECT_EQ(last[2], g.outcome["final"]["y_m"].get<double>());
  for (std::size_t i = 0; i + 1 < g.trajectory.size(); ++i) {
    EXPECT_FALSE(outside(g.trajectory[i])) << "row " << i;
    EXPECT_NEAR(g.trajectory[i][0], 0.1 * static_cast<double>(i), 1e-9);
  }
}

// The same drive for 20 s ends at its duration, inside the world: a normal end as well.
TEST(NumericGuards, TheEndOfTheDurationIsANormalEnd) {
  const GuardRun g = run_guarded({"drive", FUSELAB_TEST_DATA_DIR "/worlds/open_wall.sdf", "--start", "1,-1,-45", "--weights",
                                  "avoid=1,wander=1", "--duration", "20"});
  EXPECT_EQ(g.r.exit_code, 0) << g.r.err;
  EXPECT_EQ(g.out_files, kDriveOutputs);
  ASSERT_TRUE(g.outcome.is_object());
  EXPECT_EQ(g.outcome["end"], "duration");
  EXPECT_NEAR(g.outcome["duration_s"].get<double>(), 20.0, 1e-9);
  EXPECT_EQ(g.trajectory.size(), 200u);
}

// ramp10.sdf: a 10° ramp whose top face meets the ground at x = 1.013 m. With the tip guard at 5° the
// run fails when the robot climbs onto it, with its outputs written up to that moment; at 20° the
// same 12 s drive climbs it and succeeds.
TEST(NumericGuards, RobotTiltedPastTheTipAngleFailsTheRunAtTheRampWithItsOutputs) {
  const GuardRun g = run_guarded({"drive", "@bad/ramp10.sdf", "--start", "0,0,0", "--cmd", "0.3,0", "--duration", "12",
                                  "--robot-config", "@bad/config_tip5.yaml"});
  expect_one_failure_line(g.r, "the robot tipped over");
  const double x = number_after(g.r.err, "(x ");
  EXPECT_GE(x, 1.013 - 0.3) << g.r.err;  // the robot frame is at the axle: the wheels reach the ramp first
  EXPECT_LE(x, 1.013 + 0.6) << g.r.err;
  EXPECT_EQ(g.out_files, kDriveOutputs);
  ASSERT_TRUE(g.outcome.is_object());
  EXPECT_EQ(g.outcome["end"], "tipped_over");
  EXPECT_EQ(g.outcome["final"]["x_m"].get<double>(), x);
  EXPECT_LT(g.outcome["duration_s"].get<double>(), 12.0);
  ASSERT_FALSE(g.trajectory.empty());
  EXPECT_EQ(g.trajectory.back()[1], x);
  EXPECT_EQ(g.trajectory.back()[0], g.outcome["duration_s"].get<double>());

  const GuardRun ok = run_guarded({"drive", "@bad/ramp10.sdf", "--start", "0,0,0", "--cmd", "0.3,0", "--duration", "12",
                                   "--robot-config", "@bad/config_tip20.yaml"});
  EXPECT_EQ(ok.r.exit_code, 0) << ok.r.err;
  EXPECT_EQ(ok.out_files, kDriveOutputs);
  EXPECT_EQ(ok.outcome["end"], "duration");
}

// The NaN/Inf guard (physics blew up) cannot be reached through valid inputs: every loader rejects
// non-finite numbers (see the table above), so it is left to the sim module's own tests.

}  // namespace
