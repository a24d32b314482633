// joystick.csv: written with shortest round-trip numbers, replayed exactly at the recording's control period.
#include "demo/joystick_log.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>

#include "core/error.h"
#include "core/files.h"
#include "demo/scripted_teacher.h"
#include "support/expect_input_error.h"

namespace fuselab {
namespace {

constexpr double kPeriod_s = 0.05;

std::filesystem::path temp_path(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("fuselab_demo_" + std::to_string(::getpid()) + "_" + name);
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Drives a kinematic unicycle with a source for n ticks; returns the axes used and the final pose.
struct Drive {
  std::vector<StickAxes> axes;
  Pose2 final_X_WR;
};
Drive drive(JoystickSource& src, int n_ticks) {
  const TeleopConfig teleop;
  Drive out;
  DriveState s;
  for (int tick = 0; tick < n_ticks && !src.finished(); ++tick) {
    s.time_s = tick * kPeriod_s;
    const StickAxes a = src.next(s);
    out.axes.push_back(a);
    const double v = a.axis_lin * teleop.v_max_mps, w = a.axis_ang * teleop.omega_max_radps;
    s.X_WR.x += v * std::cos(s.X_WR.yaw) * kPeriod_s;
    s.X_WR.y += v * std::sin(s.X_WR.yaw) * kPeriod_s;
    s.X_WR.yaw = wrap_angle(s.X_WR.yaw + w * kPeriod_s);
    s.v_mps = v;
    s.omega_radps = w;
  }
  out.final_X_WR = s.X_WR;
  return out;
}

TEST(JoystickLog, FormatsShortestRoundTripNumbers) {
  JoystickLog log;
  log.add(0.0, {0.1, -0.3});
  log.add(0.05, {1.0 / 3.0, -0.0});
  EXPECT_EQ(log.to_csv(), "t_s,axis_lin,axis_ang\n0,0.1,-0.3\n0.05,0.3333333333333333,0\n");
}

TEST(JoystickLog, ReplayReproducesARecordedDemonstrationExactly) {
  // record a noisy scripted demonstration
  Route route;
  route.waypoints_W = {{0.0, 0.0}, {3.0, 0.0}, {3.0, 2.0}};
  ScriptedTeacher teacher(route, TeacherConfig{}, TeleopConfig{}, kPeriod_s, 11);
  const Drive recorded = drive(teacher, 2000);
  ASSERT_TRUE(teacher.finished());
  JoystickLog log;
  for (std::size_t i = 0; i < recorded.axes.size(); ++i) log.add(static_cast<double>(i) * kPeriod_s, recorded.axes[i]);
  const auto path = temp_path("joystick.csv");
  log.write(path);

  // replay it: the same axes bit for bit, tick by tick, and so the same final pose
  ReplaySource replay(path.string(), kPeriod_s);
  const Drive replayed = drive(replay, 2000);
  std::filesystem::remove(path);
  EXPECT_TRUE(replay.finished());
  ASSERT_EQ(replayed.axes.size(), recorded.axes.size());
  for (std::size_t i = 0; i < recorded.axes.size(); ++i) {
    ASSERT_TRUE(same_bits(replayed.axes[i].axis_lin, recorded.axes[i].axis_lin)) << "tick " << i;
    ASSERT_TRUE(same_bits(replayed.axes[i].axis_ang, recorded.axes[i].axis_ang)) << "tick " << i;
  }
  EXPECT_TRUE(same_bits(replayed.final_X_WR.x, recorded.final_X_WR.x));
  EXPECT_TRUE(same_bits(replayed.final_X_WR.y, recorded.final_X_WR.y));
  EXPECT_TRUE(same_bits(replayed.final_X_WR.yaw, recorded.final_X_WR.yaw));
}

TEST(JoystickLog, ReplayRejectsAnotherControlPeriod) {
  const std::string text = "t_s,axis_lin,axis_ang\n0,0,0\n0.05,0.1,0\n0.1,0.2,0\n";
  EXPECT_NO_THROW(ReplaySource(text, "joystick.csv", 0.05));
  EXPECT_INPUT_ERROR(ReplaySource(text, "joystick.csv", 0.1), "joystick.csv", 3, "control period is 0.1 s");
  // a gap in the log (a dropped tick) is caught at its line
  EXPECT_INPUT_ERROR(ReplaySource("t_s,axis_lin,axis_ang\n0,0,0\n0.05,0,0\n0.15,0,0\n", "joystick.csv", 0.05), "joystick.csv", 4, "");
  // and the timeline checks still apply
  EXPECT_THROW(ReplaySource("t_s,axis_lin,axis_ang\n0,0,0\n0.05,3,0\n", "joystick.csv", 0.05), InputError);
}

}  // namespace
}  // namespace fuselab
