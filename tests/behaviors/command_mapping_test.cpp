// The command mapping of docs/architecture.md, zone by zone and on each boundary, and its inverse.
#include "behaviors/command_mapping.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/angles.h"
#include "core/error.h"
#include "core/yaml.h"

namespace fuselab {
namespace {

CommandMappingConfig test_config() {
  CommandMappingConfig c;
  c.v_fwd_mps = 0.4;
  c.v_rev_mps = 0.2;
  c.omega_turn_radps = 0.6;
  c.k_omega = 1.5;
  c.epsilon = 1e-6;
  return c;
}

TEST(CommandMapping, StopsBelowEpsilon) {
  const CommandMapping m(test_config());
  for (Vec2 f : {Vec2(0.0, 0.0), Vec2(5e-7, 5e-7), Vec2(-9e-7, 0.0)}) {
    const Command c = m.map(f);
    EXPECT_EQ(c.v_mps, 0.0);
    EXPECT_EQ(c.omega_radps, 0.0);
  }
  EXPECT_EQ(m.map(Vec2(std::nan(""), 1.0)).v_mps, 0.0);
  EXPECT_EQ(m.map(Vec2(2e-6, 0.0)).v_mps, 0.4);  // just above ε
}

TEST(CommandMapping, FrontZoneDrivesAndTurnsProportionally) {
  const CommandMapping m(test_config());
  const Command ahead = m.map({3.0, 0.0});
  EXPECT_EQ(ahead.v_mps, 0.4);
  EXPECT_EQ(ahead.omega_radps, 0.0);
  const Command left30 = m.map(Vec2::polar(deg_to_rad(30.0), 7.0));
  EXPECT_EQ(left30.v_mps, 0.4);
  EXPECT_NEAR(left30.omega_radps, 1.5 * kPi / 6.0, 1e-12);
  const Command right20 = m.map(Vec2::polar(deg_to_rad(-20.0)));
  EXPECT_NEAR(right20.omega_radps, -1.5 * deg_to_rad(20.0), 1e-12);
}

TEST(CommandMapping, FortyFiveDegreesIsStillFront) {
  const CommandMapping m(test_config());
  const Command c = m.map({1.0, 1.0});  // exactly 45°
  EXPECT_EQ(c.v_mps, 0.4);
  EXPECT_NEAR(c.omega_radps, 1.5 * kPi / 4.0, 1e-12);
  const Command d = m.map({2.0, -2.0});
  EXPECT_EQ(d.v_mps, 0.4);
  EXPECT_NEAR(d.omega_radps, -1.5 * kPi / 4.0, 1e-12);
  // a hair past 45°: turn in place
  const Command e = m.map({1.0, 1.0 + 1e-12});
  EXPECT_EQ(e.v_mps, 0.0);
  EXPECT_EQ(e.omega_radps, 0.6);
}

TEST(CommandMapping, SideZonesTurnInPlace) {
  const CommandMapping m(test_config());
  for (double deg : {46.0, 90.0, 134.0}) {
    const Command l = m.map(Vec2::polar(deg_to_rad(deg)));
    EXPECT_EQ(l.v_mps, 0.0) << deg;
    EXPECT_EQ(l.omega_radps, 0.6) << deg;
    const Command r = m.map(Vec2::polar(deg_to_rad(-deg)));
    EXPECT_EQ(r.v_mps, 0.0) << deg;
    EXPECT_EQ(r.omega_radps, -0.6) << deg;
  }
}

TEST(CommandMapping, RearZoneBacksAlongTheVector) {
  const CommandMapping m(test_config());
  const Command back = m.map({-1.0, 0.0});  // straight behind
  EXPECT_EQ(back.v_mps, -0.2);
  EXPECT_EQ(back.omega_radps, 0.0);
  const Command c = m.map({-1.0, 1.0});  // exactly 135°: rear; θ - π = -45°
  EXPECT_EQ(c.v_mps, -0.2);
  EXPECT_NEAR(c.omega_radps, -1.5 * kPi / 4.0, 1e-12);
  const Command d = m.map(Vec2::polar(deg_to_rad(-160.0)));  // θ + π = 20°
  EXPECT_EQ(d.v_mps, -0.2);
  EXPECT_NEAR(d.omega_radps, 1.5 * deg_to_rad(20.0), 1e-12);
  // a hair inside 135°: side zone
  EXPECT_EQ(m.map({-1.0, 1.0 + 1e-12}).v_mps, 0.0);
  // backing with v < 0 and ω = k(θ - π): the rear of R swings towards f (f at 160° → ω < 0 → the
  // tail, which points at 180°, turns towards 160°)
  EXPECT_LT(m.map(Vec2::polar(deg_to_rad(160.0))).omega_radps, 0.0);
}

TEST(CommandMapping, InverseDecodesTheCommand) {
  const CommandMapping m(test_config());
  EXPECT_NEAR(*m.inverse(0.3, 0.75), 0.5, 1e-15);
  EXPECT_NEAR(*m.inverse(0.3, 3.0), 2.0, 1e-15);  // a teacher may turn harder than the controller
  EXPECT_NEAR(*m.inverse(-0.1, 0.75), 0.5 - kPi, 1e-15);
  EXPECT_NEAR(*m.inverse(-0.1, -0.75), -0.5 + kPi, 1e-15);
  EXPECT_EQ(*m.inverse(-0.1, 0.0), kPi);
  EXPECT_FALSE(m.inverse(0.0, 0.6));   // turning in place: cannot tell
  EXPECT_FALSE(m.inverse(0.0, 0.0));   // stopped
  EXPECT_FALSE(m.inverse(std::nan(""), 0.0));
}

TEST(CommandMapping, InverseOfMapRecoversTheAngleWhereItCanTell) {
  const CommandMapping m(test_config());
  int told = 0;
  for (int i = -3600; i <= 3600; ++i) {
    const double theta = deg_to_rad(0.05 * i);
    const Command c = m.map(Vec2::polar(theta, 2.5));
    const auto back = m.inverse(c);
    if (c.v_mps == 0.0) {
      EXPECT_FALSE(back);
      EXPECT_GT(std::abs(theta), kPi / 4.0 - 1e-9);
      EXPECT_LT(std::abs(theta), 3.0 * kPi / 4.0 + 1e-9);
      continue;
    }
    ASSERT_TRUE(back);
    ++told;
    EXPECT_NEAR(wrap_angle(*back - theta), 0.0, 1e-12) << theta;
  }
  EXPECT_EQ(told, 2 * 901 + 2 * 899 + 1);  // |θ| ≤ 45° and |θ| ≥ 135° in 0.05° steps (±180° both)
}

TEST(CommandMapping, DefaultsAndYaml) {
  const CommandMapping m;
  EXPECT_EQ(m.config().v_fwd_mps, 0.3);
  // defaults: ω continuous at 45° (k·45° = ω_turn)
  EXPECT_NEAR(m.map({1.0, 1.0}).omega_radps, m.map({1.0, 1.0 + 1e-9}).omega_radps, 1e-9);
  const CommandMappingConfig c = CommandMappingConfig::from_yaml(
      load_yaml_string("v_fwd_mps: 0.5\nomega_turn_deg_s: 90\nk_omega: 2\n", "c.yaml"), "c.yaml");
  EXPECT_EQ(c.v_fwd_mps, 0.5);
  EXPECT_NEAR(c.omega_turn_radps, kPi / 2.0, 1e-15);
  EXPECT_EQ(c.k_omega, 2.0);
  // k·45° beyond 300°/s would saturate and lose the inverse
  EXPECT_THROW(CommandMappingConfig::from_yaml(load_yaml_string("k_omega: 7\n", "c.yaml"), "c.yaml"), InputError);
  EXPECT_THROW(CommandMappingConfig::from_yaml(load_yaml_string("v_fwd_mps: 0\n", "c.yaml"), "c.yaml"), InputError);
  EXPECT_THROW(CommandMappingConfig::from_yaml(load_yaml_string("speed: 1\n", "c.yaml"), "c.yaml"), InputError);
}

}  // namespace
}  // namespace fuselab
