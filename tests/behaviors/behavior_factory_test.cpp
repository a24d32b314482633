#include "behaviors/behavior_factory.h"

#include <gtest/gtest.h>

#include "core/angles.h"
#include "core/error.h"
#include "core/yaml.h"
#include "support/expect_input_error.h"

namespace fuselab {
namespace {

TEST(BehaviorFactory, MakesEveryKnownBehavior) {
  for (const std::string& name : known_behavior_names()) {
    const auto b = make_behavior(name, YAML::Node(), "e.yaml");
    ASSERT_TRUE(b);
    EXPECT_EQ(b->name(), name);
    EXPECT_TRUE(is_known_behavior(name));
  }
  EXPECT_FALSE(is_known_behavior("sonarAvoid"));
}

TEST(BehaviorFactory, SettingsReachTheBehavior) {
  const YAML::Node cfg = load_yaml_string("horizon_m: 3\n", "e.yaml");
  auto avoid = make_behavior("avoid", cfg, "e.yaml");
  Perception p;
  p.laser.bearing_rad = {0.0};
  p.laser.range_m = {1.0};
  EXPECT_NEAR(avoid->compute(p).x, -2.0, 1e-15);  // 3/1 - 1
}

TEST(BehaviorFactory, UnknownNameListsTheKnownOnes) {
  const YAML::Node cfg = load_yaml_string("\n\nhorizon_m: 3\n", "e.yaml");
  // the settings' map starts on line 3
  EXPECT_INPUT_ERROR(make_behavior("avoid_walls", cfg, "e.yaml"), "e.yaml", 3,
                     "'avoid_walls' (known: avoid, wander, attract, sonar_avoid, random");
}

TEST(BehaviorFactory, BadSettingNamesTheField) {
  const YAML::Node cfg = load_yaml_string("horizon_m: 2\nmagnitude: -1\n", "e.yaml");
  EXPECT_INPUT_ERROR(make_behavior("wander", cfg, "e.yaml"), "e.yaml", 2, "wander.magnitude");
}

}  // namespace
}  // namespace fuselab
