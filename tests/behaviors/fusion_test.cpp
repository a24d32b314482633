#include "behaviors/fusion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "behaviors/behavior_factory.h"
#include "core/error.h"
#include "support/expect_input_error.h"

namespace fuselab {
namespace {

TEST(Fusion, WeightedSum) {
  const Vec2 f = fuse({{1.0, 2.0}, {-0.5, 0.25}, {3.0, 0.0}}, {1.0, 4.0, 0.0});
  EXPECT_EQ(f.x, 1.0 - 2.0);
  EXPECT_EQ(f.y, 2.0 + 1.0);
  EXPECT_EQ(fuse({}, {}), Vec2(0.0, 0.0));
}

TEST(Fusion, ParsesWeightsInOrder) {
  const WeightedBehaviors w = parse_weights("avoid=1, wander = 3.3", known_behavior_names());
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w.names[0], "avoid");
  EXPECT_EQ(w.names[1], "wander");
  EXPECT_EQ(w.weights[0], 1.0);
  EXPECT_EQ(w.weights[1], 3.3);
  EXPECT_EQ(*w.weight("wander"), 3.3);
  EXPECT_FALSE(w.weight("attract"));
  EXPECT_EQ(parse_weights("attract=0", known_behavior_names()).weights[0], 0.0);
}

void expect_bad(const std::string& text, const std::string& fragment) {
  EXPECT_INPUT_ERROR(parse_weights(text, known_behavior_names()), "--weights", 0, fragment) << "weights: " << text;
}

TEST(Fusion, RejectsBadWeights) {
  expect_bad("", "got nothing");
  expect_bad("avoid", "expected name=weight");
  expect_bad("avoid=1,,wander=2", "expected name=weight");
  expect_bad("avod=1", "unknown behavior 'avod' (known: avoid, wander");
  expect_bad("avoid=-1", "must be ≥ 0");
  expect_bad("avoid=abc", "not a number");
  expect_bad("avoid=1x", "not a number");
  expect_bad("avoid=nan", "finite");
  expect_bad("avoid=inf", "finite");
  expect_bad("avoid=1,avoid=2", "given twice");
}

}  // namespace
}  // namespace fuselab
