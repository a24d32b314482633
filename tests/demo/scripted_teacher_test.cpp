// The scripted teacher drives a kinematic unicycle (integrated here, independent of the teacher) through
// the teleop mapping: it must follow the route's lines, stop at the end, honour its delay and be
// deterministic per seed.
#include "demo/scripted_teacher.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "core/error.h"
#include "core/yaml.h"
#include "support/expect_input_error.h"

namespace fuselab {
namespace {

constexpr double kPeriod_s = 0.05;

struct DriveRun {
  std::vector<StickAxes> axes;
  std::vector<DriveState> states;
  double max_dev_m = 0.0;  // largest distance of the robot from the route polyline
  bool finished = false;
  DriveState final_state;
};

// Unicycle: the commanded (v, ω) is the body velocity at once; 20 Euler substeps per control period.
// lag_s > 0: the body velocity follows the command with that first-order time constant (motors, inertia).
DriveRun drive(ScriptedTeacher& teacher, Pose2 start, const std::vector<Vec2>& line_W, double max_time_s = 60.0,
               double lag_s = 0.0) {
  const TeleopConfig teleop;
  DriveRun run;
  DriveState s;
  s.X_WR = start;
  const int substeps = 20;
  const double h = kPeriod_s / substeps;
  for (int tick = 0; tick * kPeriod_s < max_time_s; ++tick) {
    s.time_s = tick * kPeriod_s;
    run.states.push_back(s);
    run.max_dev_m = std::max(run.max_dev_m, distance_to_polyline(s.X_WR.position(), line_W));
    if (teacher.finished()) {
      run.finished = true;
      break;
    }
    const StickAxes a = teacher.next(s);
    run.axes.push_back(a);
    // the teleop mapping, written out here: v = axis_lin · v_max, ω = axis_ang · ω_max
    const double v_cmd = a.axis_lin * teleop.v_max_mps, w_cmd = a.axis_ang * teleop.omega_max_radps;
    double v = s.v_mps, w = s.omega_radps;
    for (int k = 0; k < substeps; ++k) {
      if (lag_s > 0.0) {
        v += (v_cmd - v) * (h / lag_s);
        w += (w_cmd - w) * (h / lag_s);
      } else {
        v = v_cmd;
        w = w_cmd;
      }
      s.X_WR.x += v * std::cos(s.X_WR.yaw) * h;
      s.X_WR.y += v * std::sin(s.X_WR.yaw) * h;
      s.X_WR.yaw = wrap_angle(s.X_WR.yaw + w * h);
    }
    s.v_mps = v;
    s.omega_radps = w;
  }
  run.final_state = s;
  return run;
}

TeacherConfig quiet() {
  TeacherConfig c;
  c.noise_lin_sigma = 0.0;
  c.noise_ang_sigma = 0.0;
  return c;
}

Route l_route() {
  Route r;
  r.waypoints_W = {{0.0, 0.0}, {4.0, 0.0}, {4.0, 3.0}};
  r.arrival_radius_m = 0.3;
  return r;
}

Route corridor_route() {
  // a straight corridor 0.8 m wide from x = 1 m to x = 7 m, walls at y = ±0.4; the route is its
  // centre line, starting 1 m before the mouth
  Route r;
  r.waypoints_W = {{0.0, 0.0}, {7.0, 0.0}};
  r.arrival_radius_m = 0.3;
  return r;
}

// Largest |y| while inside the corridor (1 m ≤ x ≤ 7 m).
double corridor_deviation(const DriveRun& run) {
  double dev = 0.0;
  for (const auto& s : run.states)
    if (s.X_WR.x >= 1.0 && s.X_WR.x <= 7.0) dev = std::max(dev, std::fabs(s.X_WR.y));
  return dev;
}

// Closest approach of the robot to a point.
double closest_approach(const DriveRun& run, Vec2 p) {
  double d = 1e9;
  for (const auto& s : run.states) d = std::min(d, (s.X_WR.position() - p).norm());
  return d;
}

void expect_arrived(const DriveRun& run, const Route& route) {
  EXPECT_TRUE(run.finished);
  EXPECT_LE((run.final_state.X_WR.position() - route.waypoints_W.back()).norm(), route.arrival_radius_m);
  EXPECT_EQ(run.final_state.v_mps, 0.0);
  EXPECT_EQ(run.final_state.omega_radps, 0.0);
}

TEST(ScriptedTeacher, FollowsLRouteWithoutNoise) {
  const Route route = l_route();
  ScriptedTeacher t(route, quiet(), TeleopConfig{}, kPeriod_s, 1);
  const DriveRun run = drive(t, {0.0, 0.0, 0.0}, route.waypoints_W);
  std::printf("L route, noise off: max deviation %.4f m, %zu ticks\n", run.max_dev_m, run.axes.size());
  EXPECT_LE(run.max_dev_m, 0.05);
  // it drives to the corner and turns there instead of cutting it
  EXPECT_LE(closest_approach(run, {4.0, 0.0}), 0.05);
  expect_arrived(run, route);
}

TEST(ScriptedTeacher, FollowsLRouteWithNoise) {
  const Route route = l_route();
  for (std::uint64_t seed : {1, 2, 3}) {
    ScriptedTeacher t(route, TeacherConfig{}, TeleopConfig{}, kPeriod_s, seed);
    const DriveRun run = drive(t, {0.0, 0.0, 0.0}, route.waypoints_W);
    std::printf("L route, noise on, seed %llu: max deviation %.4f m, %zu ticks\n",
                static_cast<unsigned long long>(seed), run.max_dev_m, run.axes.size());
    EXPECT_LE(run.max_dev_m, 0.15) << "seed " << seed;
    expect_arrived(run, route);
  }
}

TEST(ScriptedTeacher, KeepsToCorridorCentreLine) {
  // the robot starts 15 cm off the line and turned 20° away; it must be on the centre line by the mouth
  const Route route = corridor_route();
  const Pose2 start{0.0, 0.15, deg_to_rad(20.0)};
  {
    ScriptedTeacher t(route, quiet(), TeleopConfig{}, kPeriod_s, 1);
    const DriveRun run = drive(t, start, route.waypoints_W);
    std::printf("corridor, noise off: max |y| inside %.4f m\n", corridor_deviation(run));
    EXPECT_LE(corridor_deviation(run), 0.05);
    expect_arrived(run, route);
  }
  for (std::uint64_t seed : {1, 2, 3}) {
    ScriptedTeacher t(route, TeacherConfig{}, TeleopConfig{}, kPeriod_s, seed);
    const DriveRun run = drive(t, start, route.waypoints_W);
    std::printf("corridor, noise on, seed %llu: max |y| inside %.4f m\n", static_cast<unsigned long long>(seed),
                corridor_deviation(run));
    EXPECT_LE(corridor_deviation(run), 0.15) << "seed " << seed;
    expect_arrived(run, route);
  }
}

TEST(ScriptedTeacher, ToleratesASluggishRobot) {
  // a robot whose velocity lags the command by 0.2 s (roughly a real base): still on the lines
  const Route route = l_route();
  for (std::uint64_t seed : {1, 2, 3}) {
    ScriptedTeacher t(route, TeacherConfig{}, TeleopConfig{}, kPeriod_s, seed);
    const DriveRun run = drive(t, {0.0, 0.0, 0.0}, route.waypoints_W, 60.0, 0.2);
    std::printf("L route, noise on, 0.2 s lag, seed %llu: max deviation %.4f m, %zu ticks\n",
                static_cast<unsigned long long>(seed), run.max_dev_m, run.axes.size());
    EXPECT_LE(run.max_dev_m, 0.15) << "seed " << seed;
    EXPECT_TRUE(run.finished);
    EXPECT_LE((run.final_state.X_WR.position() - route.waypoints_W.back()).norm(), route.arrival_radius_m);
  }
}

// An open-loop state sequence: the robot rolls along x and its heading steps by 0.4 rad at tick 20.
std::vector<DriveState> step_sequence() {
  std::vector<DriveState> seq;
  for (int n = 0; n < 60; ++n) {
    DriveState s;
    s.time_s = n * kPeriod_s;
    s.X_WR = {0.01 * n, 0.0, n < 20 ? 0.0 : 0.4};
    s.v_mps = 0.2;
    seq.push_back(s);
  }
  return seq;
}

TEST(ScriptedTeacher, DelayShiftsTheStepResponse) {
  Route route;
  route.waypoints_W = {{0.0, 0.0}, {10.0, 0.0}};
  TeacherConfig prompt = quiet();
  prompt.delay_s = 0.0;
  TeacherConfig slow = quiet();
  slow.delay_s = 0.3;  // 6 control periods
  ScriptedTeacher a(route, prompt, TeleopConfig{}, kPeriod_s, 5);
  ScriptedTeacher b(route, slow, TeleopConfig{}, kPeriod_s, 5);
  ASSERT_EQ(a.delay_ticks(), 0);
  ASSERT_EQ(b.delay_ticks(), 6);
  std::vector<StickAxes> ya, yb;
  for (const DriveState& s : step_sequence()) {
    ya.push_back(a.next(s));
    yb.push_back(b.next(s));
  }
  // the prompt teacher reacts to the heading step at tick 20 (turns right, back towards the line)
  EXPECT_GT(ya[19].axis_ang, -1e-3);
  EXPECT_LT(ya[20].axis_ang, -0.05);
  for (std::size_t n = 0; n < yb.size(); ++n) {
    if (n < 6) {
      EXPECT_EQ(yb[n].axis_lin, 0.0) << n;  // has not reacted yet
      EXPECT_EQ(yb[n].axis_ang, 0.0) << n;
    } else {
      EXPECT_EQ(yb[n].axis_lin, ya[n - 6].axis_lin) << n;  // exactly the prompt response, 6 ticks later
      EXPECT_EQ(yb[n].axis_ang, ya[n - 6].axis_ang) << n;
    }
  }
  EXPECT_GT(yb[25].axis_ang, -1e-3);
  EXPECT_LT(yb[26].axis_ang, -0.05);
}

std::vector<StickAxes> demo_axes(std::uint64_t seed) {
  const Route route = l_route();
  ScriptedTeacher t(route, TeacherConfig{}, TeleopConfig{}, kPeriod_s, seed);
  return drive(t, {0.0, 0.0, 0.0}, route.waypoints_W).axes;
}

bool same_bits(const std::vector<StickAxes>& a, const std::vector<StickAxes>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::memcmp(&a[i].axis_lin, &b[i].axis_lin, sizeof(double)) != 0 ||
        std::memcmp(&a[i].axis_ang, &b[i].axis_ang, sizeof(double)) != 0)
      return false;
  return true;
}

TEST(ScriptedTeacher, SameSeedSameAxesBitForBit) {
  const auto a = demo_axes(7), b = demo_axes(7);
  ASSERT_FALSE(a.empty());
  EXPECT_TRUE(same_bits(a, b));
}

TEST(ScriptedTeacher, DifferentSeedsGiveDifferentDemonstrations) {
  const auto a = demo_axes(1), b = demo_axes(2), c = demo_axes(3);
  EXPECT_FALSE(same_bits(a, b));
  EXPECT_FALSE(same_bits(b, c));
  EXPECT_FALSE(same_bits(a, c));
  // the style jitter alone (noise off) also makes the seeds drive at different speeds
  const Route route = l_route();
  ScriptedTeacher t1(route, quiet(), TeleopConfig{}, kPeriod_s, 1);
  ScriptedTeacher t2(route, quiet(), TeleopConfig{}, kPeriod_s, 2);
  EXPECT_NE(t1.style().cruise_speed_mps, t2.style().cruise_speed_mps);
  EXPECT_LE(std::fabs(t1.style().cruise_speed_mps / 0.4 - 1.0), 0.05);
}

TEST(ScriptedTeacher, CruisesAtItsPreferredSpeed) {
  // on a long straight line, noise off: the stick settles at cruise / v_max
  Route route;
  route.waypoints_W = {{0.0, 0.0}, {20.0, 0.0}};
  TeacherConfig cfg = quiet();
  cfg.style_jitter = 0.0;
  cfg.style.cruise_speed_mps = 0.6;
  ScriptedTeacher t(route, cfg, TeleopConfig{}, kPeriod_s, 1);
  const DriveRun run = drive(t, {0.0, 0.0, 0.0}, route.waypoints_W, 20.0);
  ASSERT_GT(run.axes.size(), 100u);
  EXPECT_DOUBLE_EQ(run.axes[100].axis_lin, 0.6 / 1.2);
  EXPECT_EQ(run.axes[100].axis_ang, 0.0);
}

TEST(ScriptedTeacher, TurnsInPlaceWhenFacingAway) {
  // the route lies behind the robot: first it turns on the spot (axis_lin exactly 0)
  Route route;
  route.waypoints_W = {{0.0, 0.0}, {-5.0, 0.0}};
  ScriptedTeacher t(route, quiet(), TeleopConfig{}, kPeriod_s, 1);
  DriveState s;  // at the origin facing +x
  StickAxes a = t.next(s);
  for (int i = 0; i < 4; ++i) a = t.next(s);  // past the 0.2 s delay
  EXPECT_EQ(a.axis_lin, 0.0);
  EXPECT_DOUBLE_EQ(std::fabs(a.axis_ang), deg_to_rad(90.0) / deg_to_rad(300.0));
}

TEST(ScriptedTeacher, StartsAwayFromTheRoute) {
  // a start far from the first waypoint: the teacher first drives the line to it
  Route route;
  route.waypoints_W = {{2.0, 0.0}, {2.0, 2.0}};
  ScriptedTeacher t(route, quiet(), TeleopConfig{}, kPeriod_s, 1);
  const std::vector<Vec2> line{{0.0, 0.0}, {2.0, 0.0}, {2.0, 2.0}};
  const DriveRun run = drive(t, {0.0, 0.0, 0.0}, line);
  ASSERT_EQ(t.polyline_W().size(), 3u);
  EXPECT_EQ(t.polyline_W()[0], Vec2(0.0, 0.0));
  EXPECT_LE(run.max_dev_m, 0.05);
  expect_arrived(run, route);
}

TEST(ScriptedTeacherConfig, ReadsYamlStrictly) {
  const YAML::Node n = load_yaml_string(
      "delay_s: 0.3\nnoise_lin_sigma: 0.01\nnoise_ang_sigma: 0.04\nnoise_tau_s: 0.8\nstyle_jitter: 0.1\n"
      "stop_omega_deg_s: 6\nstyle:\n  cruise_speed_mps: 0.5\n  max_turn_rate_deg_s: 60\n  turn_in_place_deg: 30\n",
      "exp.yaml");
  const TeacherConfig c = TeacherConfig::from_yaml(n, "exp.yaml");
  EXPECT_EQ(c.delay_s, 0.3);
  EXPECT_EQ(c.noise_lin_sigma, 0.01);
  EXPECT_EQ(c.noise_ang_sigma, 0.04);
  EXPECT_EQ(c.noise_tau_s, 0.8);
  EXPECT_EQ(c.style_jitter, 0.1);
  EXPECT_NEAR(c.stop_omega_radps, 6.0 * kPi / 180.0, 1e-15);
  EXPECT_EQ(c.style.cruise_speed_mps, 0.5);
  EXPECT_NEAR(c.style.max_turn_rate_radps, kPi / 3.0, 1e-15);
  EXPECT_NEAR(c.style.turn_in_place_rad, kPi / 6.0, 1e-15);
  EXPECT_EQ(c.style.lookahead_m, TeacherStyle{}.lookahead_m);  // untouched default

  EXPECT_INPUT_ERROR(TeacherConfig::from_yaml(load_yaml_string("delay_s: 0.3\nstyle:\n  cruise_speed: 0.5\n", "exp.yaml"), "exp.yaml"),
                     "exp.yaml", 3, "teacher.style.cruise_speed")
      << "unknown key accepted";
  EXPECT_INPUT_ERROR(TeacherConfig::from_yaml(load_yaml_string("\n\nnoise_ang_sigma: 2\n", "exp.yaml"), "exp.yaml"), "exp.yaml", 3,
                     "noise_ang_sigma")
      << "sigma 2 accepted";
}

TEST(ScriptedTeacherConfig, RejectsAStyleFasterThanTheStick) {
  TeacherConfig c = quiet();
  c.style.cruise_speed_mps = 2.0;  // the stick gives 1.2 m/s at most
  EXPECT_THROW(ScriptedTeacher(l_route(), c, TeleopConfig{}, kPeriod_s, 1), InputError);
  TeacherConfig d = quiet();
  d.style.max_turn_rate_radps = deg_to_rad(400.0);
  EXPECT_THROW(ScriptedTeacher(l_route(), d, TeleopConfig{}, kPeriod_s, 1), InputError);
  EXPECT_THROW(ScriptedTeacher(l_route(), quiet(), TeleopConfig{}, 0.0, 1), InputError);
  Route empty;
  EXPECT_THROW(ScriptedTeacher(empty, quiet(), TeleopConfig{}, kPeriod_s, 1), InputError);
}

}  // namespace
}  // namespace fuselab
