#include "behaviors/attract.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/angles.h"
#include "core/error.h"
#include "core/yaml.h"

namespace fuselab {
namespace {

FiducialDetection fiducial(int id, double bearing_deg, double range_m = 3.0) {
  FiducialDetection f;
  f.id = id;
  f.bearing_rad = deg_to_rad(bearing_deg);
  f.range_m = range_m;
  return f;
}

TEST(Attract, UnitVectorAtTheFiducialsBearing) {
  AttractBehavior attract;
  Perception p;
  p.fiducials = {fiducial(7, 30.0)};
  const Vec2 v = attract.compute(p);
  EXPECT_NEAR(v.x, std::sqrt(3.0) / 2.0, 1e-15);
  EXPECT_NEAR(v.y, 0.5, 1e-15);
  EXPECT_EQ(attract.name(), "attract");
}

TEST(Attract, NoneInViewGivesZeroAndUnidentifiedNeverAttracts) {
  AttractBehavior attract;
  Perception p;
  EXPECT_EQ(attract.compute(p), Vec2(0.0, 0.0));
  p.fiducials = {fiducial(-1, 10.0)};
  EXPECT_EQ(attract.compute(p), Vec2(0.0, 0.0));
}

TEST(Attract, SumsGoalsAndHonoursTheFilter) {
  Perception p;
  p.fiducials = {fiducial(3, 90.0), fiducial(5, -90.0, 7.9), fiducial(5, 0.0)};
  AttractBehavior any;
  const Vec2 v = any.compute(p);  // (0,1) + (0,-1) + (1,0); range does not matter
  EXPECT_NEAR(v.x, 1.0, 1e-15);
  EXPECT_NEAR(v.y, 0.0, 1e-15);
  AttractConfig cfg;
  cfg.goal_ids = {3};
  AttractBehavior only3(cfg);
  const Vec2 w = only3.compute(p);
  EXPECT_NEAR(w.x, 0.0, 1e-15);
  EXPECT_NEAR(w.y, 1.0, 1e-15);
}

TEST(Attract, Yaml) {
  const AttractConfig c =
      AttractConfig::from_yaml(load_yaml_string("goal_ids: [1, 2]\nmagnitude: 2\n", "a.yaml"), "a.yaml");
  EXPECT_EQ(c.goal_ids, (std::vector<int>{1, 2}));
  EXPECT_TRUE(c.is_goal(2));
  EXPECT_FALSE(c.is_goal(3));
  EXPECT_THROW(AttractConfig::from_yaml(load_yaml_string("goal_ids: [1.5]\n", "a.yaml"), "a.yaml"), InputError);
  EXPECT_THROW(AttractConfig::from_yaml(load_yaml_string("goal_ids: [64]\n", "a.yaml"), "a.yaml"), InputError);
  EXPECT_THROW(AttractConfig::from_yaml(load_yaml_string("goal: 1\n", "a.yaml"), "a.yaml"), InputError);
}

}  // namespace
}  // namespace fuselab
