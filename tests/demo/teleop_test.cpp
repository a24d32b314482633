// Teleop mapping: v = axis_lin · v_max, ω = axis_ang · ω_max, and its config.
#include "demo/teleop.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/yaml.h"
#include "support/expect_input_error.h"

namespace fuselab {
namespace {

TEST(Teleop, DefaultsAreThePioneerTopSpeeds) {
  const TeleopConfig c;
  EXPECT_EQ(c.v_max_mps, 1.2);
  EXPECT_DOUBLE_EQ(c.omega_max_radps, 300.0 * kPi / 180.0);
}

TEST(Teleop, ScalesAxesLinearly) {
  TeleopConfig c;
  c.v_max_mps = 0.8;
  c.omega_max_radps = 2.0;
  const TeleopCommand full = teleop_command({1.0, -1.0}, c);
  EXPECT_EQ(full.v_mps, 0.8);
  EXPECT_EQ(full.omega_radps, -2.0);
  const TeleopCommand half = teleop_command({0.5, 0.25}, c);
  EXPECT_EQ(half.v_mps, 0.4);
  EXPECT_EQ(half.omega_radps, 0.5);
  const TeleopCommand centre = teleop_command({}, c);
  EXPECT_EQ(centre.v_mps, 0.0);
  EXPECT_EQ(centre.omega_radps, 0.0);
  // out-of-range axes are clamped, NaN reads as centred
  const TeleopCommand over = teleop_command({3.0, std::numeric_limits<double>::quiet_NaN()}, c);
  EXPECT_EQ(over.v_mps, 0.8);
  EXPECT_EQ(over.omega_radps, 0.0);
}

TEST(Teleop, InverseRoundTrips) {
  const TeleopConfig c;
  for (double v : {-1.2, -0.3, 0.0, 0.4, 1.2}) {
    for (double w : {-5.0, -0.7, 0.0, 1.1, 5.0}) {
      const StickAxes a = stick_for_command(v, w, c);
      const TeleopCommand back = teleop_command(a, c);
      EXPECT_NEAR(back.v_mps, v, 1e-12);
      EXPECT_NEAR(back.omega_radps, w, 1e-12);
    }
  }
  // beyond the stick's range the inverse saturates
  EXPECT_EQ(stick_for_command(2.4, -100.0, c).axis_lin, 1.0);
  EXPECT_EQ(stick_for_command(2.4, -100.0, c).axis_ang, -1.0);
  EXPECT_FALSE(std::signbit(clamp_axis(-0.0)));
}

TEST(Teleop, ReadsYamlInDegrees) {
  const TeleopConfig c =
      TeleopConfig::from_yaml(load_yaml_string("v_max_mps: 0.75\nomega_max_deg_s: 90\n", "t.yaml"), "t.yaml");
  EXPECT_EQ(c.v_max_mps, 0.75);
  EXPECT_DOUBLE_EQ(c.omega_max_radps, kPi / 2.0);
  const TeleopConfig d = TeleopConfig::from_yaml(YAML::Node(), "t.yaml");  // absent: defaults
  EXPECT_EQ(d.v_max_mps, 1.2);
  EXPECT_INPUT_ERROR(TeleopConfig::from_yaml(load_yaml_string("v_max_mps: 0.75\nomega_max_rad: 1\n", "t.yaml"), "t.yaml"), "t.yaml", 2,
                     "unknown key 'teleop.omega_max_rad'");
  EXPECT_INPUT_ERROR(TeleopConfig::from_yaml(load_yaml_string("v_max_mps: 0\n", "t.yaml"), "t.yaml"), "t.yaml", 1, "v_max_mps");
  TeleopConfig bad;
  bad.omega_max_radps = -1.0;
  EXPECT_THROW(bad.validate(), InputError);
}

}  // namespace
}  // namespace fuselab
